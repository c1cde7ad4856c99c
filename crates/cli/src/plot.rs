//! `airwater plot DIR`: PNG plots of a run's `bodies.csv`, `probes.csv` and `diagnostics.csv`
//! (those present) into `DIR/plots/`.

use crate::render::exit_code;
use airwater_io::PictureError;
use airwater_io::run_plots::write_run_plots;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `airwater plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// The output directory of a run.
    pub dir: PathBuf,
    /// Where the plots go (default DIR/plots).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `airwater plot`.
pub fn main(args: PlotArgs) -> ExitCode {
    let out = args.out.clone().unwrap_or_else(|| args.dir.join("plots"));
    let result = write_run_plots(&args.dir, &out).and_then(|written| {
        if written.is_empty() {
            Err(PictureError::missing(
                &args.dir,
                "nothing to plot: no bodies.csv, probes.csv or diagnostics.csv with rows",
            ))
        } else {
            Ok(written)
        }
    });
    match result {
        Ok(written) => {
            if !args.quiet {
                eprintln!(
                    "airwater: wrote {} plot(s) to {}:",
                    written.len(),
                    out.display()
                );
                for p in &written {
                    eprintln!("  {}", p.display());
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            exit_code(&e)
        }
    }
}
