use nalgebra::SVector;
use stickwhirl::dynamics::*;
use stickwhirl::model::*;
fn main() {
    let sys = Filippov::exact(StickSlip { params: Params::leine2002(), omega: 1.0 });
    let o = Options { rtol: 1e-12, atol: 1e-14, ..Options::default() };
    let mut rec = Recorder::new(Record::Nothing);
    let out = integrate(&sys, 0.0, SVector::from([0.0, 0.5]), 300.0, &o, &mut rec).unwrap();
    for d in [0.0, 1e-5, -1e-5] {
      for c in 0..2 {
        let mut z0 = out.z; z0[c] += d;
        let mut rec = Recorder::new(Record::Nothing);
        let _ = integrate(&sys, 0.0, z0, 7.0, &o, &mut rec).unwrap();
        println!("d={d} c={c}");
        for e in &rec.events { println!("  {:.15} {:?} {:?} z={:?}", e.t, e.kind, e.boundary, e.z.as_slice()); }
      }
    }
}
