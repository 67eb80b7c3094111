//! `relieflab check`: the command line of [`crate::check`].

use std::path::PathBuf;

use anyhow::{bail, Result};

/// `relieflab check DIR...`.
#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// Technique folders, folders holding them (searched), and `.rfx` workspaces.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Write the references (`<folder>/check/*.png`, `.exr`) instead of comparing; refused
    /// where CI is set.
    #[arg(long)]
    pub update: bool,
    /// Render in N contexts at once (llvmpipe spreads each picture over every core, but
    /// compiling, baking and comparing are serial: 2 took 0.7× the time of 1 on 48 small
    /// cases on 2 cores).
    #[arg(short = 'j', long, default_value_t = 1)]
    pub jobs: usize,
    /// Only the cases whose `<technique>/<case>` contains this (the failure lines name it).
    #[arg(long)]
    pub only: Option<String>,
    /// Where failure pictures go (reference, now, difference).
    #[arg(long, default_value = "check-out")]
    pub out: PathBuf,
    /// Also write the results as JUnit XML here.
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Also write the results as JSON here.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Ends the program with this status (after printing `message` when it is not empty),
/// without the "error:" of a failed command: `check`'s 1 (a case failed) and 2 (nothing
/// could run).
#[derive(Debug)]
pub struct Exit {
    pub code: u8,
    pub message: String,
}

impl std::fmt::Display for Exit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Exit {}

pub(super) fn check(args: CheckArgs) -> Result<()> {
    if args.jobs == 0 || args.jobs > 64 {
        bail!("-j {}: give 1 to 64 contexts", args.jobs);
    }
    // The report files are checked before anything renders, so a bad path costs nothing.
    let output = |path: &Option<PathBuf>, format| {
        path.as_ref().map(|p| crate::files::Output::check(p, &[format])).transpose()
    };
    let junit = output(&args.junit, crate::files::Format::Xml)?;
    let json = output(&args.json, crate::files::Format::Json)?;
    let options = crate::check::Options {
        paths: args.paths,
        update: args.update,
        jobs: args.jobs,
        only: args.only,
        out: args.out,
    };
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template("checking [{bar:30}] {pos}/{len} {msg}") {
        bar.set_style(style.progress_chars("=> "));
    }
    let report = crate::check::check(&options, &|total| bar.set_length(total), &|case| {
        bar.set_message(case.to_owned());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let report = match report {
        Ok(r) => r,
        Err(e) => return Err(Exit { code: 2, message: format!("error: {e}") }.into()),
    };
    print!("{}", crate::files::shown(&crate::check::report::table(&report)));
    if let Some(out) = &junit {
        out.write(crate::check::report::junit(&report).as_bytes())?;
        println!("wrote {}", out.path().display());
    }
    if let Some(out) = &json {
        out.write(crate::check::report::json(&report).as_bytes())?;
        println!("wrote {}", out.path().display());
    }
    match report.exit_code() {
        0 => Ok(()),
        1 => Err(Exit { code: 1, message: String::new() }.into()),
        code => Err(Exit { code, message: "nothing could be checked".into() }.into()),
    }
}
