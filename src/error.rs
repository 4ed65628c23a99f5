//! The one error type of tearpath.
//!
//! Every message states the fact that failed: which file, which field or line, what was
//! expected, and where it helps, what to change. `main` maps each variant to an exit code
//! ([`Error::exit_code`]).

use std::path::PathBuf;

/// The step of the propagation loop an error happened in ([`Error::Propagation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stage {
    /// Meshing iteration k.
    Mesh(usize),
    /// Setting up the solver on iteration k's mesh.
    Setup(usize),
    /// Mapping the previous state onto iteration k's mesh.
    Map(usize),
    /// The explicit run's static start (iteration 0).
    StaticStart,
    /// Solving to the trigger by the case's method.
    Solve(crate::case::Method),
    /// Choosing the direction on the state at time t \[s\].
    Direction(f64),
    /// Advancing the tips.
    Advance,
    /// Writing iteration k's files.
    Write(usize),
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use crate::case::Method;
        match self {
            Stage::Mesh(k) => write!(f, "meshing iteration {k}"),
            Stage::Setup(k) => write!(f, "setting up the solver on iteration {k}"),
            Stage::Map(k) => write!(f, "mapping the state onto iteration {k}"),
            Stage::StaticStart => write!(f, "the static start"),
            Stage::Solve(Method::Explicit) => write!(f, "solving to the trigger"),
            Stage::Solve(Method::QuasiStatic) => write!(f, "the static solve"),
            Stage::Solve(Method::QuasiStaticCohesive) => {
                write!(f, "the static equilibrium with cohesive springs")
            }
            Stage::Direction(t) => write!(f, "choosing the direction at t = {t:.6e} s"),
            Stage::Advance => write!(f, "advancing the tips"),
            Stage::Write(k) => write!(f, "writing iteration {k}"),
        }
    }
}

/// Result alias used throughout the crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in tearpath.
///
/// Variants are grouped by the stage that raises them. New variants go at the end of their
/// group; keep messages in the form "what failed: the fact, what was expected".
#[derive(Debug, thiserror::Error)]
pub enum Error {
    // ---- input ------------------------------------------------------------------------
    /// A file could not be read or written.
    #[error("{path}: {action}: {source}")]
    Io {
        path: PathBuf,
        /// e.g. "cannot read", "cannot create directory".
        action: &'static str,
        #[source]
        source: std::io::Error,
    },

    /// A case file is not valid JSON or does not match the schema (serde's message names the
    /// field, line and column).
    #[error("{path}: {message}")]
    CaseSyntax { path: PathBuf, message: String },

    /// A case file parses but a value is out of range or inconsistent.
    #[error("{path}: field `{field}`: {message}")]
    CaseValue {
        path: PathBuf,
        /// Dotted path of the offending field, e.g. `material.poisson_ratio`.
        field: String,
        message: String,
    },

    /// Text that would go into a gmsh script holds a character that could make it gmsh
    /// code (`crate::mesh::gmsh::text`).
    #[error("{what}: {message}")]
    ScriptText { what: String, message: String },

    /// The crack or body geometry is invalid (self-intersection, tip too close to a line, ...).
    #[error("geometry: {0}")]
    Geometry(String),

    // ---- gmsh -------------------------------------------------------------------------
    /// gmsh is not on PATH.
    #[error(
        "gmsh was not found on PATH ({0}); install it with `sudo apt-get install -y gmsh` \
         (Debian's gmsh 4.8.4 is the tested version)"
    )]
    GmshMissing(String),

    /// gmsh answered `--version` with something we do not know.
    #[error("gmsh version `{found}` is not supported: tearpath is tested with gmsh 4.8.x (Debian bookworm); {hint}")]
    GmshVersion { found: String, hint: String },

    /// gmsh ran but failed: non-zero exit, an `Error` line, a timeout, or no usable mesh.
    #[error("gmsh failed on {geo}: {message}")]
    GmshFailed { geo: PathBuf, message: String },

    // ---- mesh -------------------------------------------------------------------------
    /// A `.msh` file is malformed.
    #[error("{path}:{line}: {message}")]
    Msh {
        path: PathBuf,
        line: usize,
        message: String,
    },

    /// The mesh read back is not usable (free edges off the boundary, inverted triangles,
    /// unpaired crack faces, ...).
    #[error("mesh check failed: {0}")]
    MeshCheck(String),

    // ---- solver -----------------------------------------------------------------------
    /// The explicit solver detected an unphysical state and stopped.
    #[error(
        "solver stopped at step {step} (t = {time:.6e} s){}: {message}; {hint}",
        element.map(|e| format!(", element {e}")).unwrap_or_default()
    )]
    Solver {
        step: u64,
        /// Simulated time \[s\].
        time: f64,
        /// Offending element (triangle index, or cohesive index where stated), if any.
        element: Option<usize>,
        message: String,
        /// What to change, e.g. "lower solver.safety_factor".
        hint: String,
    },

    /// A static (quasi-static mode) solve failed.
    #[error("static solve failed: {0}")]
    StaticSolve(String),

    /// Stress intensity factors could not be extracted at a tip (bad input, or an
    /// integration domain that reaches a boundary other than the crack faces).
    #[error("stress intensity factors: {0}")]
    Sif(String),

    /// Newton-Raphson on a finite-strain static problem (the equilibrium state of a
    /// neo-Hookean body) stopped before its residual reached the tolerance.
    #[error(
        "static Newton solve did not converge: relative residual {residual:.3e} after \
         {iterations} iteration(s), tolerance {tolerance:.1e}: {message}"
    )]
    Newton {
        /// Newton iterations done (tangent solves).
        iterations: usize,
        /// ||R_free|| / max(reaction norm, external force norm) reached \[-\].
        residual: f64,
        /// The tolerance asked for \[-\].
        tolerance: f64,
        message: String,
    },

    // ---- propagation ------------------------------------------------------------------
    /// The propagation loop could not continue: which increment, in which step, and the
    /// error of that step (its exit code is the run's).
    #[error("propagation stopped at increment {increment}, {stage}: {source}")]
    Propagation {
        increment: usize,
        stage: Stage,
        #[source]
        source: Box<Error>,
    },

    /// A run that went to its end but whose energy balance says the answer cannot be
    /// trusted (issue 12: E = 1e300 ran at a 95% error and reported "finished").
    #[error(
        "the energy balance error reached {:.1}% (limit {:.0}%): the answer is not \
         trustworthy (a time step, load or material out of range?); every file is written",
        percent(.max_error),
        percent(.limit)
    )]
    EnergyBalance {
        /// Largest balance error of the run \[-\].
        max_error: f64,
        /// [`crate::propagate::verdict::ENERGY_FAIL`] \[-\].
        limit: f64,
    },

    /// Mapping the state between meshes failed.
    #[error("mapping: {0}")]
    Mapping(String),

    // ---- tools ------------------------------------------------------------------------
    /// A path file for `compare` is malformed.
    #[error("{path}: {message}")]
    PathFile { path: PathBuf, message: String },

    /// Two paths differ by more than the tolerance (`tearpath compare`).
    #[error("paths differ: Hausdorff distance {hausdorff:.6e} m exceeds tolerance {tol:.6e} m")]
    PathsDiffer { hausdorff: f64, tol: f64 },

    /// Wrong command-line usage not caught by clap.
    #[error("usage: {0}")]
    Usage(String),

    /// An output file cannot be produced from the data given (an array of the wrong length,
    /// a non-finite value where the format cannot hold one).
    #[error("output: {0}")]
    Output(String),
}

/// A fraction as a percentage, for messages.
fn percent(x: &f64) -> f64 {
    100.0 * x
}

impl Error {
    /// Exit code of the `tearpath` binary for this error: the one exit-code table of
    /// tearpath (the README and `docs/` show the same).
    ///
    /// | code | meaning |
    /// |---|---|
    /// | 0 | success (a run that finished, a comparison within its tolerance) |
    /// | 1 | a file could not be read or written, or an output cannot hold the data |
    /// | 2 | bad input: the case file, its geometry, a path file, the command line |
    /// | 3 | gmsh: missing, unsupported version, or it failed on a mesh |
    /// | 4 | the mesh read back is malformed or fails a check |
    /// | 5 | a solver stopped: NaN, an inverted element, an unstable step, a static solve or Newton that failed, stress intensity factors; or a run ended with an energy balance error above 10% |
    /// | 6 | the state could not be mapped between meshes |
    /// | 7 | `compare`: the paths differ by more than the tolerance |
    ///
    /// A propagation error ([`Error::Propagation`]) exits with the code of the error that
    /// stopped it, so the same gmsh failure exits 3 from `mesh` and from `run`.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Io { .. } | Error::Output(_) => 1,
            Error::CaseSyntax { .. }
            | Error::CaseValue { .. }
            | Error::Geometry(_)
            | Error::ScriptText { .. }
            | Error::PathFile { .. }
            | Error::Usage(_) => 2,
            Error::GmshMissing(_) | Error::GmshVersion { .. } | Error::GmshFailed { .. } => 3,
            Error::Msh { .. } | Error::MeshCheck(_) => 4,
            Error::Solver { .. }
            | Error::StaticSolve(_)
            | Error::Newton { .. }
            | Error::Sif(_)
            | Error::EnergyBalance { .. } => 5,
            Error::Propagation { source, .. } => source.exit_code(),
            Error::Mapping(_) => 6,
            Error::PathsDiffer { .. } => 7,
        }
    }

    /// Shorthand for an [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, action: &'static str, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            action,
            source,
        }
    }
}
