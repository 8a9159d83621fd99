//! The `omni` command line.

use clap::{Parser, Subcommand};
use omni::cli::{
    derive_command, figures_command, hopf_command, linearize_command, models_command,
    simulate_command, steady_command, verify_command, OutputFormat, Point,
};
use omni::simulate::{MethodName, SimulateRequest};

/// Exact equations of motion for nonholonomic wheeled vehicles.
#[derive(Parser)]
#[command(name = "omni", version, about)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Decide every claim of the paper (or of a claims file) by derivation: a table of
    /// verdicts, and report.md, report.json under --out. The default command.
    Verify {
        /// A claims file (default: the paper's, built in).
        #[arg(long)]
        claims: Option<String>,
        /// Where report.md, report.json, report.html and the figures are written.
        #[arg(long, default_value = "target/omni-verify")]
        out: String,
        /// Output format on standard output (text: the table; json: report.json; html:
        /// report.html; latex prints the table).
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
    /// List the built-in models.
    Models,
    /// Derive the exact equations of a model: a built-in name or a Rust source file.
    Derive {
        /// A built-in model name (see `omni models`) or a `.rs` file.
        model: String,
        /// Which model of the file (struct name or model name), when it has several.
        #[arg(long = "model")]
        select: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
    /// Linearize at a steady motion: B, det(μA − B), zero roots, Hurwitz determinants.
    Linearize {
        /// A built-in model name or a `.rs` file.
        model: String,
        /// The steady motion, e.g. "nu1=0, nu2=v, nu3=0" (new names become symbols).
        #[arg(long)]
        at: String,
        /// Exact values of parameters, e.g. "lambda=1/10, rho=2".
        #[arg(long, default_value = "")]
        params: String,
        /// Relations among parameters and inputs, read in order, e.g. "u3=-rho*u1".
        #[arg(long, default_value = "")]
        given: String,
        /// Print the Hurwitz determinants collected in powers of this symbol (text, latex).
        #[arg(long)]
        collect: Option<String>,
        /// Which model of the file, when it has several.
        #[arg(long = "model")]
        select: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
    /// Solve F(ν) = 0 for the steady motions, in families, with their stability.
    Steady {
        /// A built-in model name or a `.rs` file.
        model: String,
        /// The pseudovelocities in new unknowns, e.g. "nu1=p, nu2=r, nu3=Lambda*omega"
        /// (default: the pseudovelocities themselves).
        #[arg(long, default_value = "")]
        unknowns: String,
        /// Relations among parameters and inputs, read in order, e.g. "u3=-rho*u1".
        #[arg(long, default_value = "")]
        given: String,
        /// Print the Hurwitz determinants collected in powers of this symbol, e.g. omega.
        #[arg(long)]
        collect: Option<String>,
        /// Which model of the file, when it has several.
        #[arg(long = "model")]
        select: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
    /// Stability along a family of steady motions, its exact critical values, and the Hopf
    /// points with the first Lyapunov coefficient l₁ (Kuznetsov's, ⟨q, q⟩ = 1).
    Hopf {
        /// A built-in model name or a `.rs` file.
        model: String,
        /// Exact values of the parameters and inputs the family does not fix, e.g.
        /// "lambda=1/10, Lambda=1, rho=2, sigma=1/5".
        #[arg(long)]
        params: String,
        /// The pseudovelocities in new unknowns, as for `steady`.
        #[arg(long, default_value = "")]
        unknowns: String,
        /// Relations among parameters and inputs, as for `steady`, e.g. "u3=-rho*u1, u1=0".
        #[arg(long, default_value = "")]
        given: String,
        /// The family (counting from 1, as `steady` prints them); default: the first curve.
        #[arg(long)]
        family: Option<usize>,
        /// Also enclose l₁ exactly (certified sign).
        #[arg(long)]
        exact: bool,
        /// Which model of the file, when it has several.
        #[arg(long = "model")]
        select: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
    /// Write the paper's Figs. 2, 3 and 4 (SVG and PNG), computed by omni.
    Figures {
        /// The directory to write fig2.svg, fig2.png, ... into (created if missing).
        #[arg(long, default_value = ".")]
        out: String,
        /// Coarse figures (fewer curves, a coarser sweep), for quick checks.
        #[arg(long)]
        draft: bool,
    },
    /// Integrate the equations of motion from an initial state, monitoring the exact first
    /// integrals (energy, linear integrals) along the run.
    Simulate {
        /// A built-in model name or a `.rs` file.
        model: String,
        /// Values of the parameters, e.g. "lambda=0.1, Lambda=1.2, rho=0.5, sigma=0.8"; those
        /// the equations of motion do not contain (M, R of the built-ins) default to 1.
        #[arg(long, default_value = "")]
        params: String,
        /// The initial state, e.g. "nu1=0.3, nu2=-0.4, nu3=0.5"; unset components are 0.
        #[arg(long, default_value = "")]
        init: String,
        /// The end time (the run starts at t = 0).
        #[arg(long, allow_negative_numbers = true)]
        t_end: f64,
        /// Relative tolerance.
        #[arg(long, default_value_t = 1e-10, allow_negative_numbers = true)]
        rtol: f64,
        /// Absolute tolerance.
        #[arg(long, default_value_t = 1e-12, allow_negative_numbers = true)]
        atol: f64,
        /// The integration method.
        #[arg(long, value_enum, default_value_t = MethodName::Verner)]
        method: MethodName,
        /// Project the state onto the level set of the first integrals after each step.
        #[arg(long)]
        project: bool,
        /// The most accepted steps before the run stops with an error.
        #[arg(long, default_value_t = 1_000_000)]
        max_steps: usize,
        /// Write t and the state at every accepted step to this CSV file.
        #[arg(long)]
        csv: Option<String>,
        /// Which model of the file, when it has several.
        #[arg(long = "model")]
        select: Option<String>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
        format: OutputFormat,
    },
}

/// Stack of the thread that runs a command: parsing recurses on nesting (bounded by omni's
/// limits), and a large stack keeps every bounded input far from the end of it.
const STACK_BYTES: usize = 256 << 20;

/// Exit code of an internal error (a panic: a bug in omni), as sysexits' EX_SOFTWARE.
const EXIT_INTERNAL: i32 = 70;

fn main() {
    let args = Args::parse();
    // A panic is a bug in omni: report it as an internal error with its message and place,
    // never as a Rust backtrace.
    let panic_message = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let slot = panic_message.clone();
    std::panic::set_hook(Box::new(move |info| {
        if let Ok(mut m) = slot.lock() {
            *m = info.to_string();
        }
    }));
    let worker = std::thread::Builder::new()
        .stack_size(STACK_BYTES)
        .spawn(move || run(args))
        .map(|h| h.join());
    match worker {
        Ok(Ok(())) => {}
        Ok(Err(_)) => {
            let what = panic_message.lock().map(|m| m.clone()).unwrap_or_default();
            eprintln!("error: internal error in omni (please report it): {what}");
            std::process::exit(EXIT_INTERNAL);
        }
        Err(e) => {
            eprintln!("error: cannot start the worker thread: {e}");
            std::process::exit(EXIT_INTERNAL);
        }
    }
}

fn run(args: Args) {
    let result = match args.command.unwrap_or(Command::Verify {
        claims: None,
        out: "target/omni-verify".into(),
        format: OutputFormat::Text,
    }) {
        Command::Verify {
            claims,
            out,
            format,
        } => verify_command(claims.as_deref(), &out, format),
        Command::Models => Ok(models_command()),
        Command::Figures { out, draft } => figures_command(&out, draft),
        Command::Derive {
            model,
            select,
            format,
        } => derive_command(&model, select.as_deref(), format),
        Command::Linearize {
            model,
            at,
            params,
            given,
            collect,
            select,
            format,
        } => linearize_command(
            &model,
            select.as_deref(),
            &Point {
                at: &at,
                params: &params,
                given: &given,
            },
            collect.as_deref(),
            format,
        ),
        Command::Steady {
            model,
            unknowns,
            given,
            collect,
            select,
            format,
        } => steady_command(
            &model,
            select.as_deref(),
            &unknowns,
            &given,
            collect.as_deref(),
            format,
        ),
        Command::Hopf {
            model,
            params,
            unknowns,
            given,
            family,
            exact,
            select,
            format,
        } => hopf_command(
            &model,
            select.as_deref(),
            &unknowns,
            &given,
            &params,
            family,
            exact,
            format,
        ),
        Command::Simulate {
            model,
            params,
            init,
            t_end,
            rtol,
            atol,
            method,
            project,
            max_steps,
            csv,
            select,
            format,
        } => simulate_command(
            &model,
            select.as_deref(),
            &SimulateRequest {
                params,
                init,
                t_end,
                rtol,
                atol,
                method,
                project,
                max_steps,
                keep_steps: false,
            },
            csv.as_deref(),
            format,
        ),
    };
    match result {
        Ok(out) => print!("{out}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(e.exit_code());
        }
    }
}
