//! Print the natural frequencies and the rated operating point of the default drive train.
use gearbox::{Drivetrain, ModelKind, Parameters};

fn main() -> Result<(), gearbox::Error> {
    for model in [ModelKind::Full, ModelKind::TwoMass] {
        let p = Parameters {
            model,
            ..Parameters::default()
        };
        let sim = Drivetrain::new(p)?;
        let f: Vec<String> = sim
            .natural_frequencies_hz()
            .iter()
            .map(|f| format!("{f:.1}"))
            .collect();
        println!(
            "{model:?}: N = {:.4}, f = [{}] Hz",
            sim.ratios().n,
            f.join(", ")
        );
    }
    Ok(())
}
