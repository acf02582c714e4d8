//! The file schema: conventions every store file follows, and the registry of
//! study datasets.
//!
//! # General conventions
//!
//! * One study run writes one HDF5 file, published atomically (see
//!   [`FileWriter`](crate::FileWriter)).
//! * Floating-point data are IEEE 64-bit, integers signed 64-bit, arrays in
//!   row-major (C) order with the slowest-varying dimension first. Shapes are
//!   documented below as `[n_events]`, `[n_points, n_state]`, ...
//! * Strings (attributes only) are variable-length UTF-8; h5py reads them as `str`.
//! * Every dataset carrying a physical quantity has a [`UNIT_ATTR`] attribute
//!   (`"s"`, `"rad"`, `"m"`, `"N m"`; `"1"` for dimensionless) and a
//!   [`DESCRIPTION_ATTR`] attribute, set with
//!   [`FileWriter::set_unit`](crate::FileWriter::set_unit). Units are SI written as
//!   UDUNITS-style strings.
//!
//! # Provenance (root attributes)
//!
//! Written by [`FileWriter::write_provenance`](crate::FileWriter::write_provenance)
//! from a [`Provenance`](crate::Provenance):
//!
//! | attribute | type | meaning |
//! |---|---|---|
//! | [`GIT_COMMIT_ATTR`] `git_commit` | string | commit hash of the source tree, or `"unknown"` |
//! | [`GIT_DIRTY_ATTR`] `git_dirty` | string | `"true"` if tracked files had uncommitted changes, `"false"`, or `"unknown"` |
//! | [`WORKBENCH_VERSION_ATTR`] `workbench_version` | string | workspace crate version |
//! | [`COMMAND_LINE_ATTR`] `command_line` | string | the program's arguments, shell-quoted and joined by spaces |
//! | [`CREATED_UTC_ATTR`] `created_utc` | string | creation time, ISO-8601 UTC, `YYYY-MM-DDTHH:MM:SSZ` |
//! | [`SCHEMA_VERSION_ATTR`] `schema_version` | i64 | [`SCHEMA_VERSION`] |
//!
//! Every file also gets [`HDF5_ENGINE_ATTR`] `hdf5_engine` (string) naming the
//! engine that wrote it, added at commit.
//!
//! # Parameters
//!
//! Model parameters and solver settings are attributes of a parameter group:
//! [`MODEL_PARAMETERS_GROUP`] `/parameters/model` and
//! [`SOLVER_PARAMETERS_GROUP`] `/parameters/solver` (a study may add further
//! groups under [`PARAMETERS_GROUP`] `/parameters`). For each parameter `key`:
//!
//! * attribute `key`: the value (f64, i64, string, or a 1-D array of them);
//! * attribute `key.unit` ([`PARAM_UNIT_SUFFIX`]): string unit, `"1"` if dimensionless;
//! * attribute `key.description` ([`PARAM_DESCRIPTION_SUFFIX`]): a short sentence.
//!
//! For example `/parameters/model` holds `kappa = 0.035`, `kappa.unit = "1"`,
//! `kappa.description = "..."`. HDF5 attributes cannot carry attributes, hence
//! the suffix companions. Keys may not contain `/` and are the same as in the
//! TOML parameter files. Booleans are stored as i64 0/1 with unit `"1"`.
//! `/parameters/model` also holds `bearing` (string): the back-up bearing that made the
//! file, `"pins"`, `"ring"`, `"none"` or `"turning_race"`.
//!
//! # State columns
//!
//! A state dataset (`[n, dim]`, `[dim]`, or `[n, 1 + dim]` with `tau` first) carries
//! every component of the state: the rotor's six `u, u', v, v', phi, phi'`, then the
//! bearing law's own (`psi, psi'` of the `turning_race`: `dim = 8`). Its string
//! attribute `columns` names them, comma-separated, as `RotorSystem::state_names` does:
//! `"u,du,v,dv,phi,dphi"` or `"u,du,v,dv,phi,dphi,psi,dpsi"` (`"tau,u,..."` for the
//! sampled ones). The extra states take the units of `phi`, `phi'` (`rad`, `omega`).
//!
//! # Integer enums
//!
//! A categorical value (contact mode, regime, event kind) is an i64 dataset with
//! a string attribute [`ENUM_MAPPING_ATTR`] `enum_mapping` of the form
//! `"0=free,1=pin,2=ring"` (see [`EnumMapping`]): codes are decimal integers,
//! names match `[A-Za-z0-9_]+`, entries are separated by commas, no spaces.
//! Write with [`FileWriter::write_enum`](crate::FileWriter::write_enum), which
//! refuses codes absent from the mapping.
//!
//! # Study datasets
//!
//! Each study documents its datasets here as it is added: path, type, shape,
//! unit, meaning.
//!
//! | path | type | shape | unit | meaning |
//! |---|---|---|---|---|
//! | `orbit`: `/events/time` | f64 | `[n_events]` | `1/omega` | time of each contact event |
//! | `orbit`: `/events/kind` | i64 | `[n_events]` | `1` | event kind; attribute `kinds` (and `enum_mapping`): `0=onset,1=release,2=slip_reversal,3=stick,4=unstick,5=force_peak` |
//! | `orbit`: `/events/contact` | i64 | `[n_events]` | `1` | contact: pins `0..n_pins-1`, ring `-1` |
//! | `orbit`: `/events/state` | f64 | `[n_events, dim]` | `eps`, `eps omega`, `rad`, `omega` | state `(u, u', v, v', phi, phi')` after the event, then the bearing law's own states; attribute `columns` (see State columns) |
//! | `orbit`: `/events/normal_force` | f64 | `[n_events]` | `k1 eps` | normal force at the event; at a force peak, the peak force |
//! | `orbit`: `/final_state` | f64 | `[dim]` | as `/events/state` | state at the end time; attribute `columns` |
//! | `orbit`: `/samples` (optional) | f64 | `[n_samples, 1 + dim]` | `1/omega`, then as the state | evenly spaced dense-output samples: `tau`, state; attribute `columns` (`tau,u,...`) |
//! | `fig3`: `/sweep/torque_ratio` | f64 | `[n]` | `Ta` | torque ratio of each run |
//! | `fig3`: `/sweep/status` | i64 | `[n]` | `1` | enum `1=settled,0=not_settled,-1=failed` |
//! | `fig3`: `/sweep/{settle_time,steady_duration}` | f64 | `[n]` | `1/omega` | end of the transient; length of the recorded steady part |
//! | `fig3`: `/sweep/mean_speed` | f64 | `[n]` | `omega` | mean speed of the steady part |
//! | `fig3`: `/sweep/{max_radius,max_radius_overall}` | f64 | `[n]` | `eps` | largest `\|B\|` in the steady part; over the whole run |
//! | `fig3`: `/sweep/{impact_count,touched}` | i64 | `[n]` | `1` | steady impacts; 1 if any contact at any time |
//! | `fig3`: `/sweep/regime` (with `--regimes`) | i64 | `[n]` | `1` | enum `-1=failed,0=undetermined,1=periodic,2=quasi_periodic,3=chaotic`: two indicators agreeing (Lyapunov spectrum with saltation, 0-1 test, period) |
//! | `fig3`: `/sweep/period` (with `--regimes`) | i64 | `[n]` | `1` | period on the rotor-angle section, 0 if none |
//! | `fig3`: `/sweep/{largest_exponent,zero_one_k}` (with `--regimes`) | f64 | `[n]` | `omega`, `1` | largest Lyapunov exponent; 0-1 test `K` |
//! | `fig3`: `/impacts/offsets` | i64 | `[n + 1]` | `1` | impacts of run `i` are rows `offsets[i]..offsets[i+1]` of `/impacts/*` |
//! | `fig3`: `/impacts/{peak_force,torque_ratio,time}` | f64 | `[m]` | `k1 eps`, `Ta`, `1/omega` | peak normal force of each steady contact interval, its run's torque ratio, time of the peak |
//! | `fig3`: `/impacts/position` | f64 | `[m, 2]` | `eps` | disk centre `(u, v)` at the peak (Figure 4's impact points) |
//! | `fig3`: `/impacts/contact` | i64 | `[m]` | `1` | pins `0..n_pins-1`, ring `-1` |
//! | `fig3`: root `impacts_{first,last}_torque_ratio`, `contact_{first,last}_torque_ratio`, `enlargements`, `steady_criterion` | attrs | | | where steady impacts (any contact) appear and stop; the enlarged regions; the transient criterion |
//! | `fig6`: `/torque_ratio` | f64 | `[n]` | `Ta` | torque ratios |
//! | `fig6`: `/{pinned,ring_only,free}/mean_speed` | f64 | `[n]` | `omega` | final mean speed with pins, ring only, no bearing |
//! | `fig6`: `/{pinned,ring_only,free}/{status,impact_count,touched}` | i64 | `[n]` | `1` | as in `fig3` |
//! | `fig6`: `/pinned_matches_free` | i64 | `[n]` | `1` | 1 where the pinned rotor ends impactless at the free rotor's speed |
//! | `fig9`: `/{pinned,ring_only,free}/{time,radius,speed}` | f64 | `[n]` | `1/omega`, `eps`, `omega` | run-up from rest: sample times, lateral displacement `\|B\|`, rotor speed `phi'`; group attributes `impacts`, `final_speed`, `late_mean_speed` (last quarter), `passage_time` (first sample past the critical speed, NaN if none) |
//! | `fig9`: `/{pinned,ring_only,free}/samples` | f64 | `[n, 1 + dim]` (`[n, 7]` for the rotor alone) | `1/omega`, state units | `tau` and the state at each sample (`columns` attribute) |
//! | `fig9`: `/{pinned,ring_only,free}/onsets`, `/{...}/final_state` | f64 | `[m]`, `[dim]` | `1/omega`, state units | contact onset times; the state at `t_end` (attribute `columns`) |
//! | `ta`: `/kappa_sweep/kappa` | f64 | `[n_kappa]` | `1` | eccentricity ratios of the undamped sweep |
//! | `ta`: `/kappa_sweep/{coefficient,coefficient_lo,coefficient_hi}` | f64 | `[n_kappa]` | `1` | `T_min / kappa^(4/3)`: bracket midpoint and ends (captured, passed) |
//! | `ta`: `/kappa_sweep/{ratio,zeta,peak_radius,t_pass,n_runs}` | f64 | `[n_kappa]` | `1`, `1`, `eps`, `1/omega`, `1` | `T_min/Ta`, damping, peak whirl radius and passage time of the passing run, runs made |
//! | `ta`: `/damping/kappa`, `/damping/zeta_hat` | f64 | `[n_k]`, `[n_zh]` | `1` | axes of the damping sweep, `zeta_hat = zeta kappa^(-2/3)` |
//! | `ta`: `/damping/<as /kappa_sweep>` | f64 | `[n_k, n_zh]` | as above | the same columns per `(kappa, zeta_hat)` |
//! | `ta`: `/reduced/{zeta_hat,coefficient}` | f64 | `[n_zh]` | `1` | `kappa -> 0` limit from the parameter-free slow system |
//! | `ta`: `/cases` | f64 | `[n_cases, 2]` | `1` | `(kappa, zeta)` of every case |
//! | `ta`: `/runs/case`, `/runs/verdict` | i64 | `[n_runs]` | `1` | case index; enum `0=captured,1=passed,2=undetermined` |
//! | `ta`: `/runs/{r,t_pass,peak_radius,max_speed,window_min_speed,capture_max_speed,speed_end,t_end,t_limit}` | f64 | `[n_runs]` | `1`, `1/omega`, `eps`, `omega`... | every bisection run |
//! | `ta`: root `threshold_coefficient`, `threshold_ratio` (single-case mode) | f64 attr | | `1` | `T_min / kappa^(4/3)`, `T_min / Ta` |
//! | `calibrate`: `/evaluations/values` | f64 | `[n_eval, n_free]` | `1` | free-parameter values of every evaluation; attribute `columns` |
//! | `calibrate`: `/evaluations/model` | f64 | `[n_eval, 5]` | `1` | `kappa, cq_hat, zeta, kp, mu` of the evaluated set (NaN if rejected) |
//! | `calibrate`: `/evaluations/{upper,lower}` | f64 | `[n_eval]` | `Ta` | upper threshold (no pin touch above), lower threshold (no touch and subcritical below) |
//! | `calibrate`: `/evaluations/objective` | f64 | `[n_eval]` | `1` | `ln(upper/27.5)^2 + ln(lower/1.5)^2`, or the penalty |
//! | `calibrate`: `/evaluations/{phase,penalised,runs}` | i64 | `[n_eval]` | `1` | enum `0=landscape,1=search,2=sensitivity`; 1 if penalised; runs made |
//! | `calibrate`: `/evaluations/{bracket,scan_changes}` | i64 | `[n_eval, 2]` | `1` | per threshold (upper, lower): enum `0=found,1=below_range,2=above_range,-1=failed`; predicate changes along the scan |
//! | `calibrate`: `/evaluations` attr `reasons` | string | | | `index: reason` lines for penalised or flagged evaluations |
//! | `calibrate`: `/landscape/{kappa,cq_hat}` | f64 | `[n_k]`, `[n_c]` | `1` | axes of the landscape grid |
//! | `calibrate`: `/landscape/{objective,upper,lower}` | f64 | `[n_k, n_c]` | `1`, `Ta`, `Ta` | objective and thresholds on the grid |
//! | `calibrate`: `/sensitivity/{factor,upper,lower}` | f64 | `[n_s]` | `1`, `Ta`, `Ta` | factor applied to one parameter (attribute `parameters` names it per row) and the thresholds |
//! | `calibrate`: root `seed`, `best_{upper,lower,objective,values}`, `target_{upper,lower}`, `bounds`, `threshold_method`, `nelder_mead_{iterations,termination}` | attrs | | | the fit's result and method |
//! | `lyapunov`: `/lyapunov/spectrum` | f64 | `[dim]` | `omega` | Lyapunov exponents, QR of the tangent flow with saltation, in column order (decreasing in practice) |
//! | `lyapunov`: `/lyapunov/std_error` | f64 | `[dim]` | `omega` | block-averaged standard error of each exponent |
//! | `lyapunov`: `/lyapunov/clone_max` | f64 | `[1]` | `omega` | largest exponent from a perturbed copy; attributes `std_error`, `mismatched` |
//! | `lyapunov`: `/lyapunov/history` | f64 | `[n, 1 + dim]` | `1/omega`, `omega` | running estimates: column 0 the averaging time since the frame was aligned, then the exponents; attribute `columns` |
//! | `lyapunov`: `/lyapunov/clone_history` | f64 | `[n, 2]` | `1/omega`, `omega` | running clone estimate: averaging time, exponent |
//! | `lyapunov`: `/lyapunov` attrs `averaging_time`, `t_renorm`, `t_start`, `events`, `flow_index` | attrs | | | averaging time, re-orthonormalisation interval, end of the transient, switching events averaged over, index of the flow's exponent (-1 none) |
//! | `lyapunov`: `/zero_one_k` | f64 | `[1]` | `1` | 0-1 test `K` on the speed `phi'` at the section `phi = 0 mod 2 pi` (NaN: fewer than 100 points) |
//! | `lyapunov`: `/section/points` | f64 | `[m, 1 + dim]` | `1/omega`, then as the state | crossings of `phi = 0 mod 2 pi` (rising): `tau`, state; attribute `columns` |
//! | `lyapunov`: `/period` | i64 | `[1]` | `1` | returns per period on the section; 0 none up to `k_max`, -1 not tested |
//! | `lyapunov`: root `regime`, `regime_dissent`, `regime_support`, `mean_speed`, `settled` | attrs | | | `periodic(k)`, `quasi-periodic`, `chaotic` or `undetermined`; dissenting indicators; supporting verdicts; mean speed; transient criterion met |
//! | `fig4`: `/impacts/points` | f64 | `[m, 3]` | `Ta`, `eps`, `eps` | steady impacts of the source sweep (attribute `source`): torque ratio, disk centre `(u, v)` at the force peak |
//! | `fig4`: `/impacts/contact` | i64 | `[m]` | `1` | pins `0..n_pins-1`, ring `-1` |
//! | `fig4`: `/orbits/torque_ratio` | f64 | `[k]` | `Ta` | torque ratio of orbit group `/orbits/<i>` |
//! | `fig4`, `fig5`: `/orbits/<i>/orbit`, `/<run>/orbit` (`run` = `rest`, `displaced`) | f64 | `[n, 3]` | `1/omega`, `eps`, `eps` | steady part: `tau, u, v`; group attributes `impacts`, `revolutions`, `impacts_per_revolution`, `mean_speed`, `t_start`, `settled`, `label` (and `u0` in `fig5`) |
//! | `fig5`: `/<run>/impact_points` | f64 | `[m, 2]` | `eps` | disk centre at each contact onset of the steady part |
//! | `fig5`: `/<run>/contacts_hit` | i64 | `[k]` | `1` | contacts touched in the steady part (pins `0..n_pins-1`, ring `-1`) |
//! | `fig4`, `fig5`: `/bearing/curve_<j>` | f64 | `[n, 2]` | `eps` | disk-centre workspace: curve 0 the ring `\|B\| = R0`, then pin `j-1`'s contact arc `\|P - B\| = rho` |
//! | `basins`: `/basins/<x>`, `/basins/<y>` (`x`, `y` the axes' keys, default `u0`, `v0`; group attributes `x_axis`, `y_axis`) | f64 | `[nx]`, `[ny]` | `eps` (or `eps omega`) | initial coordinates of the grid's columns and rows (cell centres) |
//! | `basins`: `/basins/labels` | i64 | `[ny, nx]` | `1` | attractor of each initial condition (index into `/attractors`); `-1` unresolved or failed |
//! | `basins`: `/basins/status` | i64 | `[ny, nx]` | `1` | enum `2=cycled,1=steady,0=unresolved,-1=failed`: how each run's attractor was identified |
//! | `basins`: `/basins/{t_end,mean_speed,impacts_per_revolution}` | f64 | `[ny, nx]` | `1/omega`, `omega`, `1` | time the run stopped; mean speed and contact onsets per revolution on its attractor |
//! | `basins`: `/basins/fractions`, `/basins/counts` | f64, i64 | `[n_attractors]` | `1` | basin fraction and cell count of each attractor |
//! | `basins`: `/basins` attrs `entropy`, `boundary_entropy`, `unresolved_fraction`, `torque_ratio`, `box_size` | f64, i64 | | `1` | basin entropy `S_b`, boundary basin entropy `S_bb` (boxes of `box_size^2` cells), unresolved fraction, the torque of the grid |
//! | `basins`: `/attractors/<i>/section_points` | f64 | `[m, 5]` | `eps`, `eps omega`, `eps`, `eps omega`, `omega` | the attractor on `phi = 0 mod 2 pi` (rising): `(u, u', v, v', phi')`, its cycle or the tail of its first run (the rotor's coordinates only; attribute `columns` = `u,du,v,dv,dphi`); group attributes `impacts_per_revolution`, `mean_speed`, `period` (0 none), `contacts`, `max_radius`, `fraction`, `label` |
//! | `basins`: `/continued/{torque_ratio,gap}/values` (group attributes `parameter`, `grid`) | f64 | `[n]` | `Ta` or `eps` | values of the continued parameter (`torque_ratio`; `lp` or `R0`) |
//! | `basins`: `/continued/{torque_ratio,gap}/{fractions,mean_speed,impacts_per_revolution}` | f64 | `[n, k]` | `1`, `omega`, `1` | per value, each attractor's basin fraction, mean speed and impacts per revolution (canonical order, NaN padding) |
//! | `basins`: `/continued/{torque_ratio,gap}/{unresolved,entropy,boundary_entropy}` | f64 | `[n]` | `1` | unresolved fraction, `S_b`, `S_bb` at each value |
//! | `basins`: root `attractor_criterion` | string attr | | | how runs stop and how attractors are matched |
//! | `regimes`: `/regimes/torque_ratio`, `/regimes/gap` (attribute `parameter`: `lp` or `R0`) | f64 | `[nr]`, `[ng]` | `Ta`, `eps` | the map's axes |
//! | `regimes`: `/regimes/{impacts_per_revolution,mean_speed}` | f64 | `[ng, nr]` | `1`, `omega` | impacts per revolution and mean speed of each cell's steady part |
//! | `regimes`: `/regimes/regime` | i64 | `[ng, nr]` | `1` | enum `-1=failed,0=undetermined,1=periodic,2=quasi_periodic,3=chaotic`, as `fig3 --regimes` |
//! | `regimes`: `/regimes/{period,status}` | i64 | `[ng, nr]` | `1` | period on the section (0 none); steady run `1=settled,0=not_settled,-1=failed` |
//! | `regimes`: `/regimes/{largest_exponent,zero_one_k}` | f64 | `[ng, nr]` | `omega`, `1` | largest Lyapunov exponent (with saltation); 0-1 test `K` |
//! | `regimes`: `/regimes/max_multiplier` | f64 | `[ng, nr]` | `1` | largest Floquet multiplier modulus of `P^k` (periodic(k); `k = 1` for a contact-free steady part); NaN otherwise or if the shooting failed |
//! | `regimes`: `/regimes/{window_events,settle_time}` | f64 | `[ng, nr]` | `1`, `1/omega` | switching events in the Lyapunov window; end of the transient |
//! | `regimes`: `/regimes/whirl_grazing/{gap,torque_ratio,speed,closed_form}` (attribute `parameter` on `gap`, `stopped` on `torque_ratio`) | f64 | `[m]` | `eps`, `Ta`, `omega`, `Ta` | the contact-free whirl's grazing of the pins, continued through the map's gap values: located `T/Ta` and speed, and the closed form's `T/Ta` (`rotor::curves`); absent with `--quick` or `--no-grazing-curve` |
//! | `branches`: `/seeds` | f64 | `[n_seeds]` | `1` | seed values of the continuation parameter (root attribute `continuation_parameter`: `torque_ratio`, `R0` or `lp`; `n_branches`) |
//! | `branches`: `/branches/<i>/<parameter>` | f64 | `[n]` | `1` | continuation parameter at each point (`torque_ratio` in `Ta`; with `R0`/`lp` also `/branches/<i>/torque_ratio`, fixed); group attributes `returns` (k), `section_phase`, `seed`, `stop` |
//! | `branches`: `/branches/<i>/state` | f64 | `[n, dim]` | `eps`, `eps omega`, `rad`, `omega` | orbit point on the section `phi = section_phase (mod 2 pi)`: `u, u', v, v', phi, phi'`, then the bearing law's own states; attribute `columns` |
//! | `branches`: `/branches/<i>/period` | f64 | `[n]` | `1/omega` | time of `k` section returns |
//! | `branches`: `/branches/<i>/multipliers` | f64 | `[n, dim-1, 2]` | `1` | Floquet multipliers `(re, im)` of `P^k` (saltation-aware), decreasing modulus |
//! | `branches`: `/branches/<i>/stable` | i64 | `[n]` | `1` | 1 if every multiplier is inside the unit circle |
//! | `branches`: `/branches/<i>/peak_force` | f64 | `[n, m]` | `k1 eps` | peak normal force of each contact interval of the period, in time order, NaN padding |
//! | `branches`: `/branches/<i>/peak_contact` | i64 | `[n, m]` | `1` | contact of each interval: pins `0..n_pins-1`, ring `-1`, padding `-2` |
//! | `branches`: `/branches/<i>/bifurcations/kind` | i64 | `[b]` | `1` | enum `0=fold,1=period_doubling,2=neimark_sacker,3=grazing` (sign changes of the test functions, located) |
//! | `branches`: `/branches/<i>/bifurcations/{<parameter>,critical_distance}` | f64 | `[b]` | `1` | located parameter value; distance of the nearest multiplier to `+1`, `-1` or the unit circle there (large: a jump across it, not a smooth crossing) |
//! | `branches`: `/branches/<i>/bifurcations/{multipliers,state}` | f64 | `[b, dim-1, 2]`, `[b, dim]` | `1`; as `state` | multipliers and section point at the located point (`state`: attribute `columns`) |

use crate::error::{Result, StoreError};

/// Version of this schema, stored as root attribute [`SCHEMA_VERSION_ATTR`].
/// Bump when a documented name, type or shape changes meaning.
pub const SCHEMA_VERSION: i64 = 1;

/// Root attribute: git commit hash.
pub const GIT_COMMIT_ATTR: &str = "git_commit";
/// Root attribute: `"true"`, `"false"` or `"unknown"`.
pub const GIT_DIRTY_ATTR: &str = "git_dirty";
/// Root attribute: workspace crate version.
pub const WORKBENCH_VERSION_ATTR: &str = "workbench_version";
/// Root attribute: command line.
pub const COMMAND_LINE_ATTR: &str = "command_line";
/// Root attribute: creation time, ISO-8601 UTC.
pub const CREATED_UTC_ATTR: &str = "created_utc";
/// Root attribute: [`SCHEMA_VERSION`].
pub const SCHEMA_VERSION_ATTR: &str = "schema_version";
/// Root attribute: the engine that wrote the file.
pub const HDF5_ENGINE_ATTR: &str = "hdf5_engine";

/// Dataset/group attribute: unit string.
pub const UNIT_ATTR: &str = "unit";
/// Dataset/group attribute: description.
pub const DESCRIPTION_ATTR: &str = "description";
/// Dataset attribute: integer enum mapping.
pub const ENUM_MAPPING_ATTR: &str = "enum_mapping";

/// Parent group of all parameter groups.
pub const PARAMETERS_GROUP: &str = "/parameters";
/// Group of model parameters.
pub const MODEL_PARAMETERS_GROUP: &str = "/parameters/model";
/// Group of solver settings.
pub const SOLVER_PARAMETERS_GROUP: &str = "/parameters/solver";
/// Suffix of a parameter's unit companion attribute.
pub const PARAM_UNIT_SUFFIX: &str = ".unit";
/// Suffix of a parameter's description companion attribute.
pub const PARAM_DESCRIPTION_SUFFIX: &str = ".description";

/// Mapping between integer codes and names of a categorical dataset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EnumMapping {
    entries: Vec<(i64, String)>,
}

fn valid_enum_name(n: &str) -> bool {
    !n.is_empty() && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl EnumMapping {
    /// Build from `(code, name)` pairs; codes and names must be unique and names
    /// match `[A-Za-z0-9_]+`.
    pub fn new<S: AsRef<str>>(entries: &[(i64, S)]) -> Result<Self> {
        let entries: Vec<(i64, String)> = entries
            .iter()
            .map(|(c, n)| (*c, n.as_ref().to_owned()))
            .collect();
        let m = EnumMapping { entries };
        m.check(&m.to_attr())?;
        Ok(m)
    }

    fn check(&self, text: &str) -> Result<()> {
        let bad = |reason| {
            Err(StoreError::BadEnumMapping {
                text: text.to_owned(),
                reason,
            })
        };
        if self.entries.is_empty() {
            return bad("no entries");
        }
        for (i, (c, n)) in self.entries.iter().enumerate() {
            if !valid_enum_name(n) {
                return bad("names must match [A-Za-z0-9_]+");
            }
            if self.entries[..i].iter().any(|(c2, n2)| c2 == c || n2 == n) {
                return bad("duplicate code or name");
            }
        }
        Ok(())
    }

    /// Parse the attribute form `"0=free,1=pin"`.
    pub fn parse(text: &str) -> Result<Self> {
        let mut entries = Vec::new();
        for item in text.split(',') {
            let Some((code, name)) = item.split_once('=') else {
                return Err(StoreError::BadEnumMapping {
                    text: text.to_owned(),
                    reason: "an entry lacks `=`",
                });
            };
            let code = code
                .parse::<i64>()
                .map_err(|_| StoreError::BadEnumMapping {
                    text: text.to_owned(),
                    reason: "a code is not a decimal integer",
                })?;
            entries.push((code, name.to_owned()));
        }
        let m = EnumMapping { entries };
        m.check(text)?;
        Ok(m)
    }

    /// The attribute form `"0=free,1=pin"`.
    pub fn to_attr(&self) -> String {
        self.entries
            .iter()
            .map(|(c, n)| format!("{c}={n}"))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Name of a code.
    pub fn name_of(&self, code: i64) -> Option<&str> {
        self.entries
            .iter()
            .find(|(c, _)| *c == code)
            .map(|(_, n)| n.as_str())
    }

    /// Code of a name.
    pub fn code_of(&self, name: &str) -> Option<i64> {
        self.entries
            .iter()
            .find(|(_, n)| n == name)
            .map(|(c, _)| *c)
    }

    /// The `(code, name)` pairs in order.
    pub fn entries(&self) -> &[(i64, String)] {
        &self.entries
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enum_mapping_round_trip_and_errors() {
        let m = EnumMapping::new(&[(0, "free"), (1, "pin"), (2, "ring")]).unwrap();
        assert_eq!(m.to_attr(), "0=free,1=pin,2=ring");
        assert_eq!(EnumMapping::parse(&m.to_attr()).unwrap(), m);
        assert_eq!(m.code_of("ring"), Some(2));
        assert!(EnumMapping::parse("0=a,0=b").is_err());
        assert!(EnumMapping::parse("x=a").is_err());
        assert!(EnumMapping::new(&[(0, "has space")]).is_err());
    }
}
