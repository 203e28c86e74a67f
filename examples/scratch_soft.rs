use seatdyn::analysis::excitation::{Excitations, RandomVibration, Signal};
use seatdyn::analysis::measured_frf::{measure, MeasureOptions};
use seatdyn::mechanics::System;
use seatdyn::model::Model;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let sys = System::new(Model::load(&path).unwrap()).unwrap();
    for rms in [0.25, 2.0] {
        let input = sys.model.find_input("seat:z").unwrap();
        let v = RandomVibration::new((0.5, 20.0), rms, 1);
        let exc = Excitations::single(&sys.model, input, Signal::random(&v).unwrap());
        let opts = MeasureOptions {
            duration: 120.0,
            dt: 4e-3,
            settle: 4.0,
            segment: 8.0,
            band: (0.5, 20.0),
        };
        let est = measure(&sys, &exc, &opts, &mut |_| {}).unwrap();
        let q = est.names.iter().position(|n| n == "AM_seat_pan_z").unwrap();
        print!("rms {rms}:");
        for (i, f) in est.frequencies_hz.iter().enumerate() {
            if i % 8 == 0 {
                print!(
                    " {:.1}:{:.0}/{:.2}",
                    f,
                    est.values[q][i].norm(),
                    est.coherence[q][i]
                );
            }
        }
        println!();
    }
}
