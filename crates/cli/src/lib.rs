//! The `sulky` command line.
//!
//! Data goes to stdout (or `-o FILE`), diagnostics and progress to stderr. Exit codes are part
//! of the contract scripts rely on: 0 success, 1 a runtime or model error (a malformed
//! expression included), 2 a usage error (reported by clap), 3 `check` found errors, 4 a solver
//! failure. JSON field names are documented in `docs/cli.md` and stay stable.
//!
//! # Example
//!
//! The `sulky` binary is this crate's [`main`] and nothing else. It runs command lines such as
//!
//! ```text
//! sulky check models/examples/sdof.yaml
//! sulky modes models/examples/sdof.yaml --format json
//! sulky simulate models/examples/sdof.yaml --t-end 5 -o sdof.csv
//! sulky sweep models/examples/sdof.yaml --vary 'k=linspace(1000, 9000, 9)' --metric 'amplitude(x)'
//! ```
//!
//! ```no_run
//! fn main() -> std::process::ExitCode {
//!     sulky_cli::main()
//! }
//! ```
//!
//! The grammar is [`Cli`] (clap derive), so a command line can be parsed without running it;
//! a usage error is exit code 2:
//!
//! ```
//! use clap::Parser;
//! use sulky_cli::{Cli, Command, Format};
//!
//! let argv = ["sulky", "check", "models/examples/sdof.yaml", "--set", "k=60", "--format", "json"];
//! let cli = Cli::try_parse_from(argv).unwrap();
//! assert!(matches!(
//!     cli.command,
//!     Some(Command::Check(ref a)) if a.set == ["k=60"] && a.format == Format::Json
//! ));
//! let usage = Cli::try_parse_from(["sulky", "check", "--no-such-flag"]).unwrap_err();
//! assert_eq!(usage.exit_code(), 2);
//! ```

use std::process::ExitCode;

use clap::Parser;

pub use args::{CheckArgs, Cli, Command, CompareArgs, EomArgs, ExprCommand, Format};

/// Writes command output to stdout. A closed pipe (`sulky eom big.yaml | head`) ends the
/// process quietly with success instead of a panic; any other write error is reported.
pub(crate) fn write_stdout(text: &str) {
    write_stdout_with(|out| out.write_all(text.as_bytes()));
}

/// Lets `write` write to stdout through a buffer (a serialiser that writes as it goes), with
/// [`write_stdout`]'s handling of a closed pipe and of a failed write.
pub(crate) fn write_stdout_with(
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) {
    use std::io::Write;
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    if let Err(e) = write(&mut out).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write the output: {e}");
        std::process::exit(i32::from(EXIT_ERROR));
    }
}

/// `println!` to stdout through [`write_stdout`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::write_stdout(&format!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` to stdout through [`write_stdout`].
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::write_stdout(&format!($($arg)*))
    };
}
pub(crate) use {out, outln};

mod args;
mod binary;
mod equilibrium_cmd;
mod expr_cmd;
mod flags;
mod frf_cmd;
mod merge_cmd;
mod model_cmd;
mod modes_cmd;
mod optimize_cmd;
mod output;
mod parquet;
mod run_cmd;
mod signal_cmd;
mod simulate_cmd;
mod sweep_cmd;
mod sweep_plot;

/// Exit code: a runtime or model error.
pub const EXIT_ERROR: u8 = 1;

/// Runs the command line with the process arguments.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(mib) = cli.max_input {
        let _ = model_cmd::MAX_INPUT.set(mib << 20);
    }
    let result = match cli
        .command
        .unwrap_or(Command::Run(args::RunArgs::default()))
    {
        Command::Run(a) => run_cmd::run(&a),
        Command::Expr { command } => expr_cmd::run(&command),
        Command::Check(a) => model_cmd::check(&a),
        Command::Eom(a) => model_cmd::eom(&a),
        Command::Simulate(a) => simulate_cmd::run(&a),
        Command::Sweep(a) => sweep_cmd::sweep(&a),
        Command::Merge(a) => merge_cmd::merge(&a),
        Command::Optimize(a) => optimize_cmd::optimize(&a),
        Command::Compare(a) => model_cmd::compare(&a),
        Command::Modes(a) => modes_cmd::modes(&a),
        Command::Equilibrium(a) => equilibrium_cmd::equilibrium(&a),
        Command::Frf(a) => frf_cmd::frf(&a),
        Command::Signal(a) => signal_cmd::signal(&a),
        Command::Schema(_) => {
            out!("{}", sulky_model::schema::schema_text());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure { code, message }) => {
            let message = flags::in_modal_flags(&message);
            if !message.is_empty() {
                eprint!("{message}");
                if !message.ends_with('\n') {
                    eprintln!();
                }
            }
            ExitCode::from(code)
        }
    }
}

/// A command that failed: the exit code and what to print on stderr.
#[derive(Debug)]
pub(crate) struct Failure {
    code: u8,
    message: String,
}

impl Failure {
    pub(crate) fn error(message: impl Into<String>) -> Self {
        Failure {
            code: EXIT_ERROR,
            message: message.into(),
        }
    }
}
