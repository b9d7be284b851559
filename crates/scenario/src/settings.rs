//! The one table of settings: every key of the scenario document a front end can give, with
//! its command-line flag, its Python keyword, the short form of its value on the command line,
//! its default, unit and meaning, and the commands that take it.
//!
//! The CLI builds its flags and `--help` from this table (clap's builder API), lays each flag
//! given onto the document at its key ([`Document::flag`](crate::Document::flag)), and refuses
//! what a command does not use from it; docs/scenarios.md's table of settings is generated
//! from it ([`markdown`]) and checked against it by a test, as is the Python package's stub
//! file. A setting is added here once, with its key in the schema ([`crate::schema`]).

use crate::grammar::Grammar;

/// A command of the CLI (and the matching Python function, where there is one).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cmd {
    /// `shapeplan plan`.
    Plan,
    /// `shapeplan collocate`.
    Collocate,
    /// `shapeplan simulate`.
    Simulate,
    /// `shapeplan sweep`.
    Sweep,
    /// `shapeplan montecarlo`.
    Montecarlo,
    /// `shapeplan table2`.
    Table2,
    /// `shapeplan experiments`.
    Experiments,
    /// `shapeplan inspect`.
    Inspect,
    /// `shapeplan animate`.
    Animate,
}

impl Cmd {
    /// Every command that takes settings, in the order of `shapeplan --help`.
    pub const ALL: [Cmd; 9] = [
        Cmd::Plan,
        Cmd::Collocate,
        Cmd::Simulate,
        Cmd::Sweep,
        Cmd::Montecarlo,
        Cmd::Table2,
        Cmd::Experiments,
        Cmd::Inspect,
        Cmd::Animate,
    ];

    /// The command's name.
    pub fn as_str(self) -> &'static str {
        match self {
            Cmd::Plan => "plan",
            Cmd::Collocate => "collocate",
            Cmd::Simulate => "simulate",
            Cmd::Sweep => "sweep",
            Cmd::Montecarlo => "montecarlo",
            Cmd::Table2 => "table2",
            Cmd::Experiments => "experiments",
            Cmd::Inspect => "inspect",
            Cmd::Animate => "animate",
        }
    }

    /// Whether the command reads a scenario document (`--scenario NAME|FILE`).
    pub fn reads_documents(self) -> bool {
        matches!(
            self,
            Cmd::Plan | Cmd::Collocate | Cmd::Simulate | Cmd::Sweep | Cmd::Montecarlo | Cmd::Table2
        )
    }

    /// The document's top-level keys the command reads: a key it reads but does not use is
    /// refused, a key it does not read (another command's table) is left to that command (and
    /// checked by `validate`).
    pub fn reads(self, top: &str) -> bool {
        let problem = matches!(
            top,
            "system" | "preset" | "set" | "trajectory" | "contributions" | "constrain" | "planner"
        );
        match self {
            Cmd::Plan => problem || top == "output",
            Cmd::Collocate => problem || top == "collocation" || top == "output",
            Cmd::Simulate => problem || top == "simulation" || top == "output",
            Cmd::Sweep => problem || top == "sweep" || top == "output",
            Cmd::Montecarlo => {
                problem || top == "simulation" || top == "montecarlo" || top == "output"
            }
            // Table II's problems are the paper's: a document's problem is refused, not ignored.
            Cmd::Table2 => problem || top == "collocation" || top == "table2",
            Cmd::Experiments | Cmd::Inspect | Cmd::Animate => false,
        }
    }
}

/// One setting.
#[derive(Clone, Copy, Debug)]
pub struct Setting {
    /// The document's key, dotted (`simulation.noise`); `None` for the few flags that are the
    /// command line's own (`--scenario`, `--json`, …).
    pub key: Option<&'static str>,
    /// The flag, without `--`; `None` for keys only a file or Python gives.
    pub flag: Option<&'static str>,
    /// The keyword of the Python function of the command (`shapeplan.montecarlo(…, noise=…)`),
    /// where it takes the setting as one; every key is also a key of the dicts `Problem` takes.
    pub python: Option<&'static str>,
    /// The flag's short form.
    pub grammar: Grammar,
    /// The flag's value as `--help` names it, where the grammar's name says too little
    /// (`NAME|FILE`, `K/N`); `None`: [`Grammar::value_name`].
    pub metavar: Option<&'static str>,
    /// The default as the document's value (TOML value text), where it is one; the test of
    /// the table checks that writing it changes nothing.
    pub default: Option<&'static str>,
    /// The default as `--help` and the docs say it.
    pub default_doc: &'static str,
    /// Unit of the value (empty for none).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// The commands that use it.
    pub commands: &'static [Cmd],
    /// Given more than once on the command line, each gives one more entry (`--set`,
    /// `--constrain`, `--vary`); every other flag is refused when repeated.
    pub repeat: bool,
    /// A flag of the trajectory: any one given describes the trajectory whole, replacing the
    /// file's.
    pub trajectory: bool,
}

use Cmd::*;

const PROBLEM: &[Cmd] = &[Plan, Collocate, Simulate, Sweep, Montecarlo];
const SYSTEM: &[Cmd] = &[
    Plan, Collocate, Simulate, Sweep, Montecarlo, Inspect, Animate,
];
const CONTRIBUTIONS: &[Cmd] = &[Plan, Collocate, Simulate, Sweep, Montecarlo, Inspect];
const COLLOCATE_TABLE2: &[Cmd] = &[Collocate, Table2];
const SIMULATE_MONTECARLO: &[Cmd] = &[Simulate, Montecarlo];
const OUTPUT_DIR: &[Cmd] = &[Plan, Collocate, Simulate, Sweep, Montecarlo, Experiments];
const FIGURES: &[Cmd] = &[Plan, Collocate, Simulate];
const DOCUMENTS: &[Cmd] = &[Plan, Collocate, Simulate, Sweep, Montecarlo, Table2];
const JSON: &[Cmd] = &[
    Plan, Collocate, Simulate, Sweep, Montecarlo, Table2, Inspect,
];

/// A setting with the common fields defaulted (no flag, no keyword, no default, one command).
const fn row(key: &'static str, grammar: Grammar, commands: &'static [Cmd]) -> Setting {
    Setting {
        key: Some(key),
        flag: None,
        python: None,
        grammar,
        metavar: None,
        default: None,
        default_doc: "",
        unit: "",
        doc: "",
        commands,
        repeat: false,
        trajectory: false,
    }
}

const fn cli(flag: &'static str, grammar: Grammar, commands: &'static [Cmd]) -> Setting {
    Setting {
        key: None,
        flag: Some(flag),
        ..row("", grammar, commands)
    }
}

impl Setting {
    const fn flag(mut self, f: &'static str) -> Self {
        self.flag = Some(f);
        self
    }
    const fn metavar(mut self, m: &'static str) -> Self {
        self.metavar = Some(m);
        self
    }
    const fn py(mut self, k: &'static str) -> Self {
        self.python = Some(k);
        self
    }
    const fn default(mut self, value: &'static str, doc: &'static str) -> Self {
        self.default = Some(value);
        self.default_doc = doc;
        self
    }
    const fn none(mut self, doc: &'static str) -> Self {
        self.default_doc = doc;
        self
    }
    const fn unit(mut self, u: &'static str) -> Self {
        self.unit = u;
        self
    }
    const fn doc(mut self, d: &'static str) -> Self {
        self.doc = d;
        self
    }
    const fn repeat(mut self) -> Self {
        self.repeat = true;
        self
    }
    const fn trajectory(mut self) -> Self {
        self.trajectory = true;
        self
    }
}

/// Every setting, in the order of docs/scenarios.md's table.
pub static SETTINGS: &[Setting] = &[
    // The command line's own.
    cli("scenario", Grammar::Text, DOCUMENTS)
        .metavar("NAME|FILE")
        .none("none (the defaults)")
        .doc("The scenario document: a built-in scenario by name (body-line, body-bezier, arms-forward, body-arms, arms-waving, carry; arms-lateral for simulate) or a TOML file (docs/scenarios.md); flags given with it are laid over it"),
    cli("json", Grammar::Switch, JSON)
        .none("off")
        .doc("Print the result as JSON to stdout (no table, no progress)"),
    // The problem.
    row("system", Grammar::Name, SYSTEM)
        .flag("system")
        .default("\"ballbot\"", "the registry's default, ballbot")
        .doc("System name (`shapeplan systems`)"),
    row("preset", Grammar::Name, SYSTEM)
        .flag("preset")
        .none("the system's own")
        .doc("Parameter preset"),
    row("set", Grammar::Assign, SYSTEM)
        .flag("set")
        .repeat()
        .none("none")
        .doc("Parameter override, by the names `shapeplan systems` prints, e.g. `--set m_b=60` (file: `[set]` / `m_b = 60.0`); repeatable, each name once"),
    row("trajectory.kind", Grammar::Name, PROBLEM)
        .flag("trajectory")
        .metavar("KIND")
        .trajectory()
        .default("\"line\"", "line")
        .doc("Desired trajectory: `line` (nonic, rest to rest), `bezier` (Eq. 37), `bezier43` (the paper's, 10 s), `hold` or `sequence`; a trajectory flag describes the whole trajectory, replacing the file's"),
    row("trajectory.from", Grammar::Numbers, PROBLEM)
        .flag("from")
        .trajectory()
        .none("the origin")
        .unit("m")
        .doc("Start of the line, `[x]` or `[x, y]`"),
    row("trajectory.to", Grammar::Numbers, PROBLEM)
        .flag("to")
        .trajectory()
        .default("[2.0, 0.0]", "[2, 0]")
        .unit("m")
        .doc("End of the line, `[x]` or `[x, y]`"),
    row("trajectory.at", Grammar::Numbers, PROBLEM)
        .flag("at")
        .trajectory()
        .none("the origin")
        .unit("m")
        .doc("Where a hold stands, `[x]` or `[x, y]`"),
    row("trajectory.duration", Grammar::Number, PROBLEM)
        .flag("duration")
        .trajectory()
        .default("5.0", "5")
        .unit("s")
        .doc("Duration of the line, Bézier curve or hold"),
    row("trajectory.offset", Grammar::Number, PROBLEM)
        .none("0")
        .unit("s")
        .doc("Hold this long before the trajectory starts"),
    row("trajectory.points", Grammar::Numbers, PROBLEM)
        .none("none (required by `bezier`)")
        .unit("m")
        .doc("Control points of a `bezier`, `[[x, y], …]`, at least 11"),
    row("trajectory.segments", Grammar::Text, PROBLEM)
        .none("none (required by `sequence`)")
        .doc("The segments of a `sequence` (`[[trajectory.segments]]` tables of kind line, bezier or hold)"),
    row("contributions", Grammar::Pairs, CONTRIBUTIONS)
        .flag("contributions")
        .none("body = 1")
        .doc("Contribution ratios by shape set (Eq. 24), each >= 0, summing to 1, e.g. `body=0.5,left-arm=0.25,right-arm=0.25`"),
    row("constrain", Grammar::Constrain, PROBLEM)
        .flag("constrain")
        .repeat()
        .none("none")
        .doc("A shape held to a profile (Sec. IV-C): `SHAPE=hold:DEG`, `ramp:DEG:START:RISE`, `pulse:DEG:START:RISE:HOLD:FALL` or `goals:T@DEG:…` (file: `[[constrain]]` with `shape` and `profile`); repeatable, the flags' list replaces the file's"),
    // The planner.
    row("planner.dt", Grammar::Number, PROBLEM)
        .flag("dt")
        .default("0.01", "0.01")
        .unit("s")
        .doc("Sampling step (must divide the duration)"),
    row("planner.objective", Grammar::Name, PROBLEM)
        .flag("objective")
        .default("\"position\"", "position")
        .doc("`position` (Σ‖q_x^p − q_x^d‖²) or `acceleration` (Eq. 33)"),
    row("planner.method", Grammar::Name, PROBLEM)
        .flag("method")
        .default("\"lm\"", "lm")
        .doc("`lm` (Levenberg–Marquardt), `nelder-mead`, or `k0` (no optimisation)"),
    row("planner.max_iters", Grammar::Whole, PROBLEM)
        .flag("max-iters")
        .default("100", "100")
        .doc("The planner's iteration limit (>= 1)"),
    row("planner.j_tolerance", Grammar::Number, PROBLEM)
        .default("1e-10", "1e-10")
        .doc("Relative decrease of J at which LM stops"),
    row("planner.step_tolerance", Grammar::Number, PROBLEM)
        .default("1e-10", "1e-10")
        .doc("Relative step at which LM stops"),
    row("planner.allow_nonlinear", Grammar::Switch, PROBLEM)
        .flag("allow-nonlinear")
        .default("false", "false")
        .doc("Plan even if the initial plan leaves the linear region (Sec. IV-E)"),
    // The collocation baseline.
    row("collocation.points", Grammar::Whole, COLLOCATE_TABLE2)
        .flag("points")
        .default("101", "101 (the paper's)")
        .doc("Collocation points on [0, T]"),
    row("collocation.transcription", Grammar::Name, COLLOCATE_TABLE2)
        .flag("transcription")
        .default("\"trapezoidal\"", "trapezoidal")
        .doc("`trapezoidal` or `hermite-simpson`"),
    row("collocation.epsilon", Grammar::Number, &[Collocate])
        .flag("epsilon")
        .default("1e-4", "1e-4")
        .doc("Input weight ε of the objective"),
    row("collocation.lean_limit_deg", Grammar::Number, &[Collocate])
        .flag("lean-limit-deg")
        .default("30.0", "30")
        .unit("°")
        .doc("Bound on the body lean"),
    row("collocation.torque_limit", Grammar::Number, &[Collocate])
        .flag("torque-limit")
        .none("none")
        .unit("N·m (N for the cart)")
        .doc("Bound on every input"),
    row("collocation.rest_at_end", Grammar::Switch, COLLOCATE_TABLE2)
        .flag("rest-at-end")
        .default("false", "false (free end, as Table II)")
        .doc("Require rest at the end of the path (q̇(T) = 0, shapes upright, p(T) = p^d(T)), as the planner's plans end"),
    row("collocation.max_iters", Grammar::Whole, &[Collocate])
        .flag("sqp-iters")
        .default("100", "100")
        .doc("SQP iteration limit"),
    row("collocation.init", Grammar::Name, &[Collocate])
        .flag("init")
        .default("\"zeros\"", "zeros (as the paper)")
        .doc("Initial guess: `zeros` or `plan` (the shape planner's plan)"),
    // The closed loop: one run's plant.
    row("simulation.mismatch", Grammar::Pairs, &[Simulate])
        .flag("mismatch")
        .none("none (plant = model)")
        .unit("relative")
        .doc("Plant/model mismatch, `mass=R,com=R,inertia=R` (body mass, CoM height, body inertia; 0.1 = +10 %)"),
    row("simulation.push", Grammar::Push, &[Simulate])
        .flag("push")
        .none("none")
        .unit("N, N, s, s")
        .doc("A push on the lean body, `FX,FY,START,DURATION` (file: `{ force = [fx, fy], start, duration }`; no y force on a planar system)"),
    row("simulation.friction", Grammar::Friction, &[Simulate])
        .flag("friction")
        .default("\"own\"", "own")
        .unit("N·m, N·m·s/rad")
        .doc("Friction: `own` (the system's own, per coordinate in its units: the ballbots' CMU values on the ball, Coulomb 3.82 N·m, viscous 3.68 N·m·s/rad; docs/model.md), `off`, or `COULOMB,VISCOUS` on the position coordinates (N·m on an angle, N on a cart; file: `{ coulomb, viscous }`)"),
    row("simulation.noise", Grammar::Noise, &[Simulate])
        .flag("noise")
        .default("\"off\"", "off")
        .unit("°, °/s")
        .doc("Sensor noise, standard deviations `ANGLE_DEG,RATE_DEG_S` (file: `{ angle_deg = 0.05, rate_deg_s = 0.5 }`, a part left out takes 0.05° / 0.5°/s), or `off`; seeded by `seed`"),
    row("simulation.seed", Grammar::Seed, &[Simulate])
        .flag("seed")
        .default("1", "1")
        .doc("Seed of the run's sensor noise (a whole number up to 2^64 − 1; in a file above 2^63 − 1 as a string)"),
    row("simulation.offset", Grammar::Numbers, &[Simulate])
        .flag("offset")
        .none("none")
        .unit("m")
        .doc("Initial world-position offset, `X` or `X,Y` (no y on a planar system)"),
    row("simulation.open_loop", Grammar::Switch, &[Simulate])
        .flag("open-loop")
        .default("false", "false")
        .doc("Replay the plan without the outer position loop"),
    row("simulation.control_hz", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("control-hz")
        .default("500.0", "500")
        .unit("Hz")
        .doc("Control rate"),
    row("simulation.integration_hz", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("integration-hz")
        .default("2000.0", "2000")
        .unit("Hz")
        .doc("Integration rate (a whole multiple of the control rate)"),
    row("simulation.replan.hz", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan")
        .none("no replanning (montecarlo's replanning architectures: 50)")
        .unit("Hz")
        .doc("Replan in the loop at this rate from the measured state (docs/replanning.md); the control rate a whole multiple of it"),
    row("simulation.replan.horizon", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-horizon")
        .none("to the end of the reference")
        .unit("s")
        .doc("Replanning window"),
    row("simulation.replan.blend", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-blend")
        .none("2")
        .unit("s")
        .doc("Blend time from the measured state into each new plan while the desired motion runs"),
    row("simulation.replan.hold_blend", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-hold-blend")
        .none("2.5")
        .unit("s")
        .doc("Blend time of the replans made once the desired motion has ended (the goal held; docs/replanning.md)"),
    row("simulation.replan.kind", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-kind")
        .none("responsive")
        .doc("How each new plan blends from the measured state: `responsive` (feedback from the errors) or `smooth` (flat start, no feedback)"),
    row("simulation.replan.shape_blend", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-shape-blend")
        .none("0.5")
        .unit("s")
        .doc("Shape blend time of the responsive blend"),
    row("simulation.replan.anchor", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-anchor")
        .none("plan")
        .doc("Which errors each new plan blends out: `plan` (the deviation from the current plan, with a hand-over continuous in the shape accelerations: gentle replanning, docs/replanning.md) or `desired` (the measured deviation from the desired motion, the formulation before gentle replanning)"),
    row("simulation.replan.prediction", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-prediction")
        .none("fast-modes")
        .doc("With budget timing: how each new plan predicts the state at its hand-over: `error-held` (the measured deviation from the current plan stays over the period), `closed-loop` (the shapes and rates carried over the period by the designed balancing and outer loops) or `fast-modes` (the error held but for the modes the designed loops remove within the period, carried through them; docs/replanning.md)"),
    row("simulation.replan.shape_penalty", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-shape-penalty")
        .none("off")
        .unit("m/rad")
        .doc("Weight of a penalty in each replan's objective on its shapes departing from a reference plan's (1 rad at every sample costs as much as this many metres of position error at every sample; docs/replanning.md)"),
    row("simulation.replan.shape_penalty_to", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-shape-penalty-to")
        .none("plan")
        .doc("With replan-shape-penalty: the reference plan, `plan` (the current plan, over the overlap of the new horizon) or `first-plan` (the plan made from rest, held at its end)"),
    row("simulation.replan.shape_penalty_on", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-shape-penalty-on")
        .none("actuated")
        .doc("With replan-shape-penalty: the shapes penalised, `actuated` (the actuated shapes: arms, hips) or `all` (the lean too)"),
    row("simulation.replan.arm_outer_loop", Grammar::Switch, SIMULATE_MONTECARLO)
        .flag("replan-arm-outer-loop")
        .none("false")
        .doc("Keep the arms' share of the outer position loop while replanning, as Fig. 4 does (the default: the arms track each plan only, the body keeps its share; docs/replanning.md)"),
    row("simulation.replan.estimate", Grammar::Number, SIMULATE_MONTECARLO)
        .flag("replan-estimate")
        .none("0 (the measurement)")
        .unit("s")
        .doc("Time constant of the state estimate each replan starts from in place of the raw measurement: the deviation from the current plan carried by the designed closed loop and pulled towards each measurement (0: the measurement itself; the controllers always act on the measurement; docs/replanning.md)"),
    row("simulation.replan.correction", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-correction")
        .none("shared")
        .doc("Which shapes carry each replan's correction (the part of the plan that blends its start's errors out): `shared` (by the contribution ratios, as the desired motion) or `body` (the lean body alone, where it shares the motion with other sets; docs/replanning.md)"),
    row("simulation.replan.warm_start", Grammar::Switch, SIMULATE_MONTECARLO)
        .flag("replan-warm-start")
        .none("false")
        .doc("Start each replan from the newest plan's gain as well as from K⁰ (pays with replan-max-iters, docs/replanning.md)"),
    row("simulation.replan.max_iters", Grammar::Whole, SIMULATE_MONTECARLO)
        .flag("replan-max-iters")
        .none("the planner's")
        .doc("Iteration limit of each replan's optimisation (>= 1)"),
    row("simulation.replan.predict", Grammar::Switch, SIMULATE_MONTECARLO)
        .none("true")
        .doc("With timing = budget: plan for the instant the plan takes over, from the predicted state"),
    row("simulation.replan.timing", Grammar::Name, SIMULATE_MONTECARLO)
        .flag("replan-timing")
        .none("measured (montecarlo: budget, the only timing it takes)")
        .doc("How planning time is charged: `measured` (real time on this machine) or `budget` (each plan charged the whole period: reproducible)"),
    // The Monte Carlo study: the ranges each trial's plant is drawn from.
    row("montecarlo.trials", Grammar::Whole, &[Montecarlo])
        .flag("trials")
        .py("trials")
        .default("100", "100")
        .doc("Number of trials"),
    row("montecarlo.seed", Grammar::Seed, &[Montecarlo])
        .flag("seed")
        .py("seed")
        .default("1", "1")
        .doc("The study's seed: trial i's draws depend on the seed and i only (a whole number up to 2^64 − 1; in a file above 2^63 − 1 as a string)"),
    row("montecarlo.shard", Grammar::Text, &[Montecarlo])
        .flag("shard")
        .metavar("K/N")
        .py("shard")
        .none("the whole study")
        .doc("Run only part K of N, `K/N` (1-based); merge the parts with `montecarlo merge`"),
    row("montecarlo.mismatch_max", Grammar::Number, &[Montecarlo])
        .flag("mismatch-max")
        .py("mismatch_max")
        .default("0.2", "0.2 (±20 %)")
        .unit("relative")
        .doc("Mismatch bound: body mass, CoM height and body inertia each scaled by 1 + u, u uniform in ±R; in [0, 0.9)"),
    row("montecarlo.push_max", Grammar::Number, &[Montecarlo])
        .flag("push-max")
        .py("push_max")
        .none("10 % of the robot's balancing weight W, the steady push that holds it at a 1 rad lean (the ballbot's 43.9 N)")
        .unit("N")
        .doc("Largest push: magnitude uniform in [0, F], random direction (±x on a planar system) and time"),
    row("montecarlo.push_duration", Grammar::Number, &[Montecarlo])
        .flag("push-duration")
        .py("push_duration")
        .default("0.5", "0.5")
        .unit("s")
        .doc("Push duration"),
    row("montecarlo.noise", Grammar::Noise, &[Montecarlo])
        .flag("noise")
        .py("noise")
        .none("0.05° and 2.5 λ × 0.05°/s, λ the rate at which the robot's lean grows unbalanced (the ballbot's 0.05,0.619)")
        .unit("°, °/s")
        .doc("Sensor noise on every trial, as simulate's (`ANGLE_DEG,RATE_DEG_S` or `off`), seeded per trial"),
    row("montecarlo.friction", Grammar::Friction, &[Montecarlo])
        .flag("friction")
        .py("friction")
        .default("\"own\"", "own")
        .doc("Friction on every trial, as simulate's: `own` or `off`"),
    row("montecarlo.offset_max", Grammar::Number, &[Montecarlo])
        .flag("offset-max")
        .py("offset_max")
        .none("3 % of the robot's pendulum length g/λ² (the ballbot's 0.012)")
        .unit("m")
        .doc("Largest initial position offset per coordinate (uniform in ±o)"),
    // The sweep.
    row("sweep.vary", Grammar::Text, &[Sweep])
        .flag("vary")
        .metavar("SETTING=GRID")
        .py("vary")
        .repeat()
        .none("none (one or two required)")
        .doc("A setting and its grid, `SETTING=A:B:N` (N values from A to B) or `SETTING=v1,v2,..`; once or twice (the second gives the figure's lines). Settings: duration, distance, body-share, system, or a parameter of the system (docs/sweeps.md)"),
    // Table II.
    row("table2.runs", Grammar::Whole, &[Table2])
        .flag("runs")
        .default("3", "3")
        .doc("Timed runs per solver and system; the median is reported"),
    row("table2.out", Grammar::Text, &[Table2])
        .flag("out")
        .metavar("FILE")
        .default("\"docs/results/table2.md\"", "docs/results/table2.md")
        .doc("The Markdown file to write"),
    row("table2.write", Grammar::Negated, &[Table2])
        .flag("no-write")
        .default("true", "true")
        .doc("Write the Markdown file (`--no-write`: do not, and give no `--out`)"),
    // Outputs.
    row("output.dir", Grammar::Text, OUTPUT_DIR)
        .flag("out")
        .metavar("DIR")
        .py("out")
        .none("plan, collocate, simulate: none (out/ with plot or animate); sweep: out; montecarlo: out/montecarlo; experiments: docs/results")
        .doc("Output folder"),
    row("output.plot", Grammar::Switch, FIGURES)
        .flag("plot")
        .default("false", "false")
        .doc("Also write the SVG figures into the output folder"),
    row("output.animate", Grammar::Switch, FIGURES)
        .flag("animate")
        .default("false", "false")
        .doc("Also write animation.html, the robot moving (docs/animation.md), into the output folder"),
    // Queries of one system (inspect) and the animation of files (animate): the command
    // line's own.
    cli("qs", Grammar::Numbers, &[Inspect])
        .py("qs")
        .none("none")
        .unit("rad")
        .doc("Shape configuration q_s, comma-separated (then Γ and Γ' are printed)"),
    cli("qs-dot", Grammar::Numbers, &[Inspect])
        .py("qs_dot")
        .none("0")
        .unit("rad/s")
        .doc("Shape velocities q̇_s"),
    cli("qs-ddot", Grammar::Numbers, &[Inspect])
        .py("qs_ddot")
        .none("0")
        .unit("rad/s²")
        .doc("Shape accelerations q̈_s"),
];

impl Setting {
    /// The flag's value as `--help` names it.
    pub fn value_name(&self) -> &'static str {
        self.metavar.unwrap_or(self.grammar.value_name())
    }
}

/// The setting at `key`.
pub fn by_key(key: &str) -> Option<&'static Setting> {
    SETTINGS.iter().find(|s| s.key == Some(key))
}

/// The settings `cmd` takes as flags, in table order.
pub fn flags_of(cmd: Cmd) -> impl Iterator<Item = &'static Setting> {
    SETTINGS
        .iter()
        .filter(move |s| s.flag.is_some() && s.commands.contains(&cmd))
}

/// The setting of the document at or above `key` (`simulation.replan.hz` for
/// `simulation.replan.hz`, `trajectory.kind` for itself, `set` for `set.m_b`, `constrain` for
/// `constrain`), if the table has one.
pub fn covering(key: &str) -> Option<&'static Setting> {
    let mut k = key;
    loop {
        if let Some(s) = by_key(k) {
            return Some(s);
        }
        k = k.rsplit_once('.')?.0;
    }
}

/// `flag`'s help: what it is, its unit and default.
pub fn help(s: &Setting) -> String {
    let mut h = s.doc.to_string();
    if !s.unit.is_empty() {
        h.push_str(&format!(" [{}]", s.unit));
    }
    if !s.default_doc.is_empty() && !matches!(s.grammar, Grammar::Switch | Grammar::Negated) {
        h.push_str(&format!(". Default: {}", s.default_doc));
    }
    if let Some(k) = s.key {
        h.push_str(&format!(". Key: {k}"));
    }
    h
}

/// docs/scenarios.md's table of settings, generated from [`SETTINGS`].
pub fn markdown() -> String {
    let mut out = String::from(
        "| key | flag | Python | default | unit | what | commands |\n|---|---|---|---|---|---|---|\n",
    );
    for s in SETTINGS {
        let cell = |v: Option<&str>, f: &dyn Fn(&str) -> String| v.map_or("—".to_string(), f);
        let flag = cell(s.flag, &|f| {
            let v = s.value_name();
            if v.is_empty() {
                format!("`--{f}`")
            } else {
                format!("`--{f} {v}`")
            }
        });
        let commands: Vec<&str> = s.commands.iter().map(|c| c.as_str()).collect();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            cell(s.key, &|k| format!("`{k}`")),
            flag,
            cell(s.python, &|p| format!("`{p}`")),
            if s.default_doc.is_empty() {
                "—"
            } else {
                s.default_doc
            },
            if s.unit.is_empty() { "—" } else { s.unit },
            s.doc.replace('|', "\\|"),
            commands.join(", ")
        ));
    }
    out
}
