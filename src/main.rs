//! The `omni` command line.

use clap::{Parser, Subcommand};
use omni::cli::{derive_command, linearize_command, models_command, steady_command, OutputFormat};

/// Exact equations of motion for nonholonomic wheeled vehicles.
#[derive(Parser)]
#[command(name = "omni", version, about)]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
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
}

fn main() {
    let args = Args::parse();
    let result = match args.command.unwrap_or(Command::Derive {
        model: "omniwheel".into(),
        select: None,
        format: OutputFormat::Text,
    }) {
        Command::Models => Ok(models_command()),
        Command::Derive {
            model,
            select,
            format,
        } => derive_command(&model, select.as_deref(), format),
        Command::Linearize {
            model,
            at,
            collect,
            select,
            format,
        } => linearize_command(&model, select.as_deref(), &at, collect.as_deref(), format),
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
    };
    match result {
        Ok(out) => print!("{out}"),
        Err(e) => {
            eprint!("{}", e.message);
            if !e.message.ends_with('\n') {
                eprintln!();
            }
            std::process::exit(e.code);
        }
    }
}
