#include "gait_options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cpgwalk/engine/velocity_command.h"
#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/engine/walk_parameters.h"
#include "cpgwalk/sim/control/fall_detector.h"
#include "cpgwalk/sim/env/mlp_policy.h"
#include "asset_locator.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"
#include "cpgwalk/sim/model/robot_file.h"
#include "cpgwalk/sim/model/robot_lookup.h"
#include "cpgwalk/sim/physics/physics_settings.h"
#include "cpgwalk/sim/terrain/scenario.h"

namespace cpgwalk::apps {
namespace {

// Longest run accepted: a day of simulated time. Guards against a typo (1e9) turning
// into a run that never ends.
constexpr double kMaxSeconds = 86400.0;

double parse_double(const std::string& flag, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(flag + ": expected a finite number, got '" + text + "'");
  }
  return v;
}

long long parse_integer(const std::string& flag, const std::string& text, long long lo, long long hi) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(begin, &end, 10);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE) {
    throw UsageError(flag + ": expected an integer, got '" + text + "'");
  }
  if (v < lo || v > hi) {
    throw UsageError(flag + ": " + text + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return v;
}

std::uint64_t parse_seed(const std::string& flag, const std::string& text) {
  // strtoull accepts "-1" (and wraps it), so reject signs explicitly.
  if (text.empty() || text[0] == '-' || text[0] == '+') {
    throw UsageError(flag + ": expected a non-negative integer, got '" + text + "'");
  }
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(begin, &end, 10);
  if (end == begin || *end != '\0' || errno == ERANGE) {
    throw UsageError(flag + ": expected a non-negative integer, got '" + text + "'");
  }
  return static_cast<std::uint64_t>(v);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& flag, double v, const std::string& rule) {
  if (!ok) throw UsageError(flag + ": " + fmt(v) + " " + rule);
}

// The flag of a StepAdjustment field: --step-adjustment-max-m for max_m (Python's names).
std::string step_adjustment_flag(const std::string& field) {
  std::string flag = "--step-adjustment-" + field;
  for (char& c : flag) c = c == '_' ? '-' : c;
  return flag;
}

// The engine's ranges, as Python's settings state them (a bound > 0).
void check_step_adjustment_flags(const engine::StepAdjustment& sa) {
  if (const engine::StepAdjustmentViolation bad = engine::check_step_adjustment(sa, true)) {
    throw UsageError(step_adjustment_flag(bad.field) + ": " + fmt(bad.value) + " is outside the accepted " + bad.range);
  }
}

// What a policy file decides unless a flag did (as `cpgwalk evaluate`'s
// take_policies_defaults): the physics it was trained under, and the step adjustment it
// was trained with when that was on. A file that does not read decides nothing here:
// loading it for the run names the problem.
void take_policy_defaults(GaitOptions& o, bool physics_given, bool step_adjustment_given) {
  try {
    const sim::MlpPolicy policy(o.policy_path);
    if (!physics_given && !policy.physics_preset().empty()) o.physics_preset = policy.physics_preset();
    if (!step_adjustment_given && policy.step_adjustment().gain > 0.0) o.step_adjustment = policy.step_adjustment();
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

std::string velocity_violation(double vx, double vy, double vtheta, double step_duration_s,
                               const engine::CommandLimits& limits) {
  const engine::VelocityLimits v = engine::velocity_limits(limits, step_duration_s);
  struct Component {
    const char* name;
    const char* unit;
    double value;
    engine::VelocityRange range;
    const char* command_field;
    double cmd_lower, cmd_upper;
  };
  const Component components[] = {
      {"vx", "m/s", vx, v.vx_mps, "step_length_m", limits.lower.step_length_m, limits.upper.step_length_m},
      {"vy", "m/s", vy, v.vy_mps, "step_width_m", limits.lower.step_width_m, limits.upper.step_width_m},
      {"vtheta", "rad/s", vtheta, v.vtheta_rad_s, "rotation_rad", limits.lower.rotation_rad, limits.upper.rotation_rad},
  };
  // Same tolerance as the engine's command_limit_violation, so that the printed bounds
  // themselves are accepted.
  const engine::WalkCommand cmd = engine::command_from_velocity(vx, vy, vtheta, step_duration_s);
  if (engine::command_limit_violation(cmd, limits).empty()) return {};
  for (const Component& c : components) {
    const double tol = 1e-12 * std::fmax(1.0, std::fmax(std::fabs(c.range.lower), std::fabs(c.range.upper)));
    if (c.value >= c.range.lower - tol && c.value <= c.range.upper + tol) continue;
    std::ostringstream msg;
    msg << c.name << " = " << c.value << " " << c.unit << " is outside the allowed range ["
        << c.range.lower << ", " << c.range.upper << "] " << c.unit << " for steps of "
        << step_duration_s << " s (engine limit " << c.command_field << " in [" << c.cmd_lower
        << ", " << c.cmd_upper << "])";
    return msg.str();
  }
  // Only the duration (or the default step height) can be left: name the engine's rule.
  return engine::command_limit_violation(cmd, limits);
}

GaitOptions parse_gait_options(const std::vector<std::string>& args) {
  GaitOptions o;
  o.step_duration_s = engine::WalkCommand{}.duration_s;
  bool velocity_given = false, physics_given = false, step_adjustment_given = false;

  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string flag = args[i], value;
    bool has_inline_value = false;
    if (flag.rfind("--", 0) == 0) {
      const std::size_t eq = flag.find('=');
      if (eq != std::string::npos) {  // --flag=value
        value = flag.substr(eq + 1);
        flag = flag.substr(0, eq);
        has_inline_value = true;
      }
    } else {
      throw UsageError("unexpected argument '" + flag + "' (flags start with --; see --help)");
    }
    auto next = [&]() -> std::string {
      if (has_inline_value) return value;
      // "--vx --seconds 5" is a forgotten value, not a value "--seconds". (Negative
      // numbers start with a single dash; a path starting with "--" needs --flag=PATH.)
      if (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0) throw UsageError(flag + ": missing value");
      return args[++i];
    };
    auto next_path = [&]() -> std::string {
      std::string path = next();
      if (path.empty()) throw UsageError(flag + ": empty path");
      return path;
    };
    auto no_value = [&]() {
      if (has_inline_value) throw UsageError(flag + " takes no value");
    };

    if (flag == "--help" || flag == "-h") {
      no_value();
      o.help = true;
      return o;
    } else if (flag == "--scenario") {
      o.scenario = next();
      try {
        o.scenario = sim::scenario_letter(sim::parse_scenario(o.scenario));
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--scenario: ") + e.what());
      }
    } else if (flag == "--seed") {
      o.seed = parse_seed(flag, next());
    } else if (flag == "--vx") {
      o.vx_mps = parse_double(flag, next());
      velocity_given = true;
    } else if (flag == "--vy") {
      o.vy_mps = parse_double(flag, next());
      velocity_given = true;
    } else if (flag == "--vtheta") {
      o.vtheta_rad_s = parse_double(flag, next());
      velocity_given = true;
    } else if (flag == "--seconds") {
      o.seconds = parse_double(flag, next());
      require(o.seconds > 0 && o.seconds <= kMaxSeconds, flag, o.seconds,
              "must be in (0, " + fmt(kMaxSeconds) + "] s");
    } else if (flag == "--step-duration") {
      o.step_duration_s = parse_double(flag, next());
    } else if (flag == "--physics-dt") {
      o.physics_dt_s = parse_double(flag, next());
      require(o.physics_dt_s > 0 && o.physics_dt_s <= sim::kMaxTimeStep_s, flag, o.physics_dt_s,
              "must be in (0, " + fmt(sim::kMaxTimeStep_s) + "] s");
    } else if (flag == "--physics") {
      o.physics_preset = next();
      physics_given = true;
      try {
        sim::physics_preset(o.physics_preset);
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--physics: ") + e.what());
      }
    } else if (flag == "--iterations") {
      o.solver_iterations = static_cast<int>(parse_integer(flag, next(), 1, 1000));
    } else if (flag == "--stand-seconds") {
      o.stand_seconds = parse_double(flag, next());
      require(o.stand_seconds >= 0, flag, o.stand_seconds, "must be >= 0 s");
    } else if (flag == "--noise") {
      o.noise = parse_double(flag, next());
      require(o.noise >= 0 && o.noise < 1, flag, o.noise, "must be in [0, 1)");
    } else if (flag == "--param") {
      const std::string kv = next();
      const std::size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw UsageError("--param: expected name=value, got '" + kv + "'");
      }
      const std::string name = kv.substr(0, eq);
      const double v = parse_double("--param " + name, kv.substr(eq + 1));
      o.params.emplace_back(name, v);  // checked against the robot's table once --robot is known
    } else if (flag == "--robot") {
      o.robot = next();
    } else if (flag == "--schedule") {
      o.schedule_path = next_path();
    } else if (flag == "--policy") {
      o.policy_path = next_path();
    } else if (flag == "--push") {
      o.push_force_n = parse_double(flag, next());
      require(o.push_force_n >= 0 && o.push_force_n <= 5000, flag, o.push_force_n, "must be in [0, 5000] N");
    } else if (flag == "--step-adjustment-gain") {
      o.step_adjustment.gain = parse_double(flag, next());
      step_adjustment_given = true;
    } else if (flag == "--step-adjustment-max-m") {
      o.step_adjustment.max_m = parse_double(flag, next());
      step_adjustment_given = true;
    } else if (flag == "--step-adjustment-deadband-m") {
      o.step_adjustment.deadband_m = parse_double(flag, next());
      step_adjustment_given = true;
    } else if (flag == "--model") {
      o.model_path = next_path();
    } else if (flag == "--summary") {
      o.summary_path = next_path();
    } else if (flag == "--csv") {
      o.csv_path = next_path();
    } else if (flag == "--csv-every") {
      o.csv_every = static_cast<int>(parse_integer(flag, next(), 1, 1000000));
    } else if (flag == "--progress-every") {
      o.progress_every_s = parse_double(flag, next());
      require(o.progress_every_s > 0, flag, o.progress_every_s, "must be > 0 s");
    } else if (flag == "--quiet") {
      no_value();
      o.quiet = true;
    } else {
      throw UsageError("unknown flag '" + flag + "' (see --help)");
    }
  }

  // Cross-flag checks, once every flag is known.
  try {
    o.robot_spec = std::make_shared<const sim::RobotSpec>(
        sim::load_robot_file(sim::resolve_robot_file(o.robot, robot_directories())));
  } catch (const std::exception& e) {  // an unknown robot, or a robot file that does not validate
    throw UsageError(std::string("--robot: ") + e.what());
  }
  for (const auto& [name, v] : o.params) {
    try {
      engine::WalkParameters check(std::make_shared<const engine::ParamTable>(sim::robot_param_table(*o.robot_spec)));
      check.set(engine::WalkParameters::from_name(name), v);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--param: ") + e.what());
    }
  }
  check_step_adjustment_flags(o.step_adjustment);
  if (!o.policy_path.empty()) take_policy_defaults(o, physics_given, step_adjustment_given);
  const sim::PhysicsSettings preset = sim::physics_preset(o.physics_preset);
  if (o.physics_dt_s == 0.0) o.physics_dt_s = preset.time_step_s;
  if (o.solver_iterations == 0) o.solver_iterations = preset.solver_iterations;
  const engine::CommandLimits& limits = o.robot_spec->command_limits;
  if (!(o.step_duration_s >= limits.lower.duration_s && o.step_duration_s <= limits.upper.duration_s)) {
    throw UsageError("--step-duration: " + fmt(o.step_duration_s) + " s is outside the engine's range [" +
                     fmt(limits.lower.duration_s) + ", " + fmt(limits.upper.duration_s) + "] s");
  }
  if (!o.policy_path.empty() && (velocity_given || !o.schedule_path.empty() || !o.csv_path.empty())) {
    throw UsageError("--policy drives the walk itself: it excludes --vx/--vy/--vtheta, --schedule and --csv");
  }
  if (o.push_force_n > 0 && o.policy_path.empty()) {
    throw UsageError("--push needs --policy (pushes belong to the task episode; use --policy with a policy file)");
  }
  if (!o.schedule_path.empty() && velocity_given) {
    throw UsageError("--schedule and --vx/--vy/--vtheta are exclusive: the schedule sets the command");
  }
  if (const std::string bad = velocity_violation(o.vx_mps, o.vy_mps, o.vtheta_rad_s, o.step_duration_s, limits);
      !bad.empty()) {
    throw UsageError("--" + bad);
  }
  if (o.stand_seconds >= o.seconds) {
    throw UsageError("--stand-seconds: " + fmt(o.stand_seconds) + " s leaves no walking time within --seconds " +
                     fmt(o.seconds) + " s");
  }
  return o;
}

sim::PhysicsSettings gait_physics(const GaitOptions& o) {
  sim::PhysicsSettings p = sim::physics_preset(o.physics_preset);
  if (o.physics_dt_s > 0.0) p.time_step_s = o.physics_dt_s;
  if (o.solver_iterations > 0) p.solver_iterations = o.solver_iterations;
  return p;
}

std::string gait_usage() {
  std::ostringstream s;
  const engine::CommandLimits& limits = sim::coman_robot().command_limits;  // the default --robot's
  const double t = engine::WalkCommand{}.duration_s;
  const engine::VelocityLimits v = engine::velocity_limits(limits, t);
  const sim::FallRule rule;
  const engine::StepAdjustment sa = GaitOptions{}.step_adjustment;
  std::string letters;
  for (const std::string& l : sim::scenario_names()) letters += (letters.empty() ? "" : "|") + l;
  s << "cpgwalk-gait: COMAN walking with the baseline walk engine, no Python.\n"
       "\n"
       "usage: cpgwalk-gait [--scenario "
    << letters << "] [--vx M_S] [--vy M_S] [--vtheta RAD_S]\n"
       "                    [--seconds S] [--summary FILE.json] [--csv FILE.csv] [more flags]\n"
       "\n"
       "  --scenario NAME        "
    << sim::scenario_choices(", ") << "; default " << GaitOptions{}.scenario << "\n"
       "  --seed N               terrain and noise seed, default 0\n"
       "  --vx, --vy M_S         body velocity, robot frame (forward, left), default 0\n"
       "  --vtheta RAD_S         yaw rate, counter-clockwise, default 0\n"
       "                         at the default "
    << t << " s steps: vx in [" << v.vx_mps.lower << ", " << v.vx_mps.upper << "], vy in ["
    << v.vy_mps.lower << ", " << v.vy_mps.upper << "],\n"
    << "                         vtheta in [" << v.vtheta_rad_s.lower << ", " << v.vtheta_rad_s.upper
    << "]; outside: an error, never clamped\n"
       "  --step-duration S      one step (single + double support), default "
    << t << ", in [" << limits.lower.duration_s << ", " << limits.upper.duration_s << "]\n"
    << "  --seconds S            total simulated time, standing included, default 10\n"
       "  --stand-seconds S      standing (engine Idle) before walking starts, default 1\n"
       "  --physics-dt S         physics step, default the preset's ("
    << sim::PhysicsSettings{}.time_step_s << " s for '" << sim::kDefaultPhysicsPreset
    << "'); the engine runs every round(" << engine::kUpdatePeriod_s << " / dt) steps\n"
       "  --physics PRESET       physics settings by name, default '" << sim::kDefaultPhysicsPreset
    << "', with --policy the\n"
       "                         one the policy was trained under (";
  for (std::size_t i = 0; i < sim::physics_preset_names().size(); ++i) {
    s << (i ? ", " : "") << sim::physics_preset_names()[i];
  }
  s << ")\n"
       "  --iterations N         solver iterations, default the preset's\n"
       "  --noise F              observation noise half-width (0.1 = +-10 %), default 0\n"
       "  --param NAME=VALUE     set a walk-engine parameter (repeatable), e.g. com_height=0.5\n"
       "  --schedule FILE        a command schedule instead of --vx/--vy/--vtheta (below)\n"
       "  --policy FILE          play a trained policy (cpgwalk export-policy text file): the\n"
       "                         walk-to-objective task under residual actions; --seconds is\n"
       "                         the episode's time cap\n"
       "  --push N               with --policy: push force every 4 s for 25 ms, default 0\n"
       "  --step-adjustment-gain G\n"
       "                         the engine's capture-point step adjustment, in [0, "
    << engine::kMaxStepAdjustmentGain << "], default "
    << sa.gain << "\n"
       "                         (off: the paper's engine); with --policy and none of these\n"
       "                         three flags, the one the policy was trained with\n"
       "  --step-adjustment-max-m M\n"
       "                         its largest offset per axis, in (0, "
    << engine::kMaxStepAdjustment_m << "] m, default " << sa.max_m << "\n"
    << "  --step-adjustment-deadband-m M\n"
       "                         the capture-point deviation it ignores, in [0, "
    << engine::kMaxStepAdjustment_m << "] m, default " << sa.deadband_m << "\n"
       "  --robot NAME|PATH      the robot: a name (its NAME.toml in $CPGWALK_ROBOTS, else the\n"
       "                         installed package's robots, else the source tree's) or a robot\n"
       "                         .toml file, default "
    << GaitOptions{}.robot << "\n"
       "  --model PATH           the robot's URDF; default: the one its robot file names (COMAN:\n"
       "                         $CPGWALK_ASSETS/coman/coman.urdf, else the installed package's\n"
       "                         assets, else the source tree's)\n"
       "  --summary FILE         write the JSON summary there (default: print it to stdout)\n"
       "  --csv FILE             write one row per engine update (columns below)\n"
       "  --csv-every K          only every K-th update, default 1\n"
       "  --progress-every S     sim seconds between progress lines on stderr, default 5\n"
       "  --quiet                no progress lines\n"
       "  --help                 this text\n"
       "\n"
       "Velocities become the engine's per-step command as step_length = vx T,\n"
       "step_width = 2 vy T, rotation = 2 vtheta T (T = step duration): the footstep planner\n"
       "takes the lateral and turning parts on every second step only.\n"
       "\n"
       "Schedule file: one command per line, '<t_start_s> <vx> <vy> <vtheta>' separated by\n"
       "spaces or tabs; '#' starts a comment; blank lines are ignored. t_start is simulation\n"
       "time (s, the clock starts at 0 with the standing phase); times must be >= 0 and\n"
       "strictly increasing; each command holds until the next one; before the first one the\n"
       "command is zero (stepping in place once walking has started). Every command must be\n"
       "within the limits above. Any error names the file and line; exit code 2.\n"
       "\n"
       "Fall rule (the project's sim::check_fall, after every engine update; the run stops\n"
       "with fell = true): a non-finite physics state (diverged), touching the water (water),\n"
       "a body other than the feet touching the terrain (non_foot_contact), the base below\n"
    << sim::coman_robot().fall_height_m << " m above the terrain under it (base_low; standing: ~0.49 m), or tilted more\n"
    << "than " << rule.max_tilt_rad << " rad from vertical (tilt).\n"
       "\n"
       "Summary (JSON): fell, fall_reason, sim_seconds, walk_seconds, mean_velocity [vx, vy,\n"
       "vtheta] measured in the robot's heading frame over the walking time,\n"
       "commanded_velocity (time-averaged), planned_velocity (the engine's latched command\n"
       "after its lag filter), velocity_error (measured - commanded), distance_m (path\n"
       "length of the base), steps_taken, mean_step_duration_s, step_duration_std_s,\n"
       "early_touchdowns, ik_failures, segments (one per schedule entry), scenario, seed,\n"
       "wall_seconds, real_time_factor, and the settings used (step_adjustment only when on).\n"
       "\n"
       "CSV columns: time_s, state, support_foot, phase, cmd_vx_mps, cmd_vy_mps,\n"
       "cmd_vtheta_rad_s, com_ref_x/y_m, zmp_ref_x/y_m, rfoot_ref_x/y/z_m, rfoot_ref_yaw_rad,\n"
       "lfoot_ref_..., base_x/y/z_m, base_yaw_rad, com_x/y/z_m, rfoot_contact, rfoot_fz_n,\n"
       "rcop_x/y_m, lfoot_contact, lfoot_fz_n, lcop_x/y_m, target_<joint>_rad x 23,\n"
       "q_<joint>_rad x 23. References are in the world frame; reference z is the sole height\n"
       "above the ground at the start. Measured values are taken after the update's physics\n"
       "steps; a CoP is nan without contact.\n"
       "\n"
       "Exit codes: 0 the run completed (fallen or not: read fell), 1 runtime error,\n"
       "2 bad flags or input file.\n";
  return s.str();
}

}  // namespace cpgwalk::apps
