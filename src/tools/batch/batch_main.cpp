// aerial_phri_batch: runs a scenario of the lockstep stack (simulator, controller, trajectory,
// observer, admittance) without ROS, once (`run`, optionally writing every state) or N times with
// sampled pushes over all cores (`sweep`, one CSV row per run). docs/batch.md has the commands.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "batch_run.h"
#include "batch_scenario.h"
#include "push_trial.h"

using namespace aerial_phri;
using namespace aerial_phri::batch;

namespace {

const char* kUsage =
    "usage: aerial_phri_batch run   [scenario options] [--trace FILE]\n"
    "       aerial_phri_batch sweep [scenario options] [sweep options] --out FILE.csv\n"
    "scenario options (defaults: launch/push_interaction.launch):\n"
    "  --pkg DIR              package directory with urdf/ and config/ (default: the source tree)\n"
    "  --vehicle NAME         urdf/NAME.urdf, config/NAME_<law>.yaml ... (hexarotor_tilted)\n"
    "  --law NAME             super_twisting | feedback_linearization | geometric | cascaded_pid\n"
    "  --timeline FILE        (config/timeline_push_interaction.yaml)\n"
    "  --pushes FILE|none     (config/pushes_interaction.yaml; sweep: none, pushes are sampled)\n"
    "  --observer MODE        momentum | acceleration | none (momentum)\n"
    "  --admittance BOOL      (true)      --compliant BOOL (true)\n"
    "  --disturbance-feedback BOOL (true) --model-scale X (0.9; sweep: sampled, see below)\n"
    "  --noise BOOL (true)    --seed N (noise seed, 1)    --duration S (42; sweep: 12)\n"
    "  --hover BOOL           start hovering at 1 m, armed, timeline a hold (sweep: true)\n"
    "  --tare-at S            call the observer's tare at S s (sweep: 4; run: never)\n"
    "  --envelope-fit BOOL    fit the timeline to the rotor envelope as the trajectory player does\n"
    "                         (flight.launch gives it the URDF): true; --envelope-share X (0.8)\n"
    "  --set NODE/KEY=VALUE   a setting over the node's YAML (node: controller, observer,\n"
    "                         admittance, trajectory, virtual_environment), e.g.\n"
    "                         --set admittance/stiffness=[20,20,20,1,1,1]\n"
    "  --haptic-environment NAME  the virtual environment of haptic.launch (wall | spring:\n"
    "                         config/<vehicle>_haptic_NAME.yaml) answers each state (the controller\n"
    "                         takes it with --set controller/haptic=true)\n"
    "  --hand scripted|none   haptic.launch's hand: scripted = scripts/haptic_hand.py's hand (the\n"
    "                         environment file's hand_script) holds the handle through the\n"
    "                         simulator's hand coupling (none)\n"
    "  --hand-stiffness N/m  --hand-damping N s/m  --hand-rotational-stiffness N m/rad\n"
    "  --hand-rotational-damping N m s/rad   the grip (haptic.launch's defaults per vehicle)\n"
    "sweep options (each run samples uniformly in MIN:MAX from its own seed, so results do not\n"
    "depend on the thread count):\n"
    "  --runs N (100)  --threads N (all cores)  --out FILE.csv\n"
    "  --force MIN:MAX (0.5:3 N)  --direction sphere|horizontal (sphere)  --point-radius R (0 m)\n"
    "  --push-start MIN:MAX (5:5.5 s)  --push-duration MIN:MAX (2.5:2.5 s)  --model-scale MIN:MAX (0.97:1.03)\n"
    "  --sweep-seed N (1): run i uses push seed N + i and noise seed N + i\n";

// Bounds of the whole-number options: a sweep holds every result in memory (about 100 bytes a run),
// so 10^7 runs is 1 GB; threads beyond 1024 only add contention; seeds stay below 2^53 so a seed
// printed in a CSV as a double reads back exactly.
constexpr uint64_t kMaxRuns = 10000000;
constexpr uint64_t kMaxThreads = 1024;
constexpr uint64_t kMaxSeed = (uint64_t{1} << 53);

bool parseBool(const std::string& v, const std::string& key) {
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  throw std::runtime_error(key + " must be true or false, got `" + v + "`");
}

double parseDouble(const std::string& v, const std::string& key) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(d)) throw std::runtime_error(key + " must be a number, got `" + v + "`");
  return d;
}

// A count or a seed: a whole number in [min, max], named with the valid range when refused (a
// `--runs -5` read as a double and cast to size_t would be 2^64 - 5 runs).
uint64_t parseCount(const std::string& v, const std::string& key, uint64_t min, uint64_t max) {
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v.c_str(), &end, 10);
  const bool whole = !v.empty() && !*end && errno == 0;
  if (!whole || n < 0 || static_cast<uint64_t>(n) < min || static_cast<uint64_t>(n) > max)
    throw std::runtime_error(key + " must be a whole number in [" + std::to_string(min) + ", " +
                             std::to_string(max) + "], got `" + v + "`");
  return static_cast<uint64_t>(n);
}

Range parseRange(const std::string& v, const std::string& key) {
  const auto colon = v.find(':');
  if (colon == std::string::npos) {
    const double d = parseDouble(v, key);
    return {d, d};
  }
  Range r{parseDouble(v.substr(0, colon), key), parseDouble(v.substr(colon + 1), key)};
  if (r.max < r.min) throw std::runtime_error(key + ": MIN:MAX with MIN > MAX");
  return r;
}

std::string progressBar(size_t done, size_t total, double elapsed) {
  const int width = 40;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::ostringstream s;
  s << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] " << done << "/" << total;
  char buf[64];
  const double eta = done ? elapsed * (total - done) / done : 0.0;
  std::snprintf(buf, sizeof buf, "  %.1f s, eta %.0f s ", elapsed, eta);
  return s.str() + buf;
}

int runOnce(const ScenarioOptions& so, const std::string& trace_path) {
  const Scenario sc = loadScenario(so);
  std::ofstream trace;
  if (!trace_path.empty()) {
    trace.open(trace_path);
    if (!trace) throw std::runtime_error("cannot write " + trace_path);
    trace << "# t_ns: stamp of state t_k; p (m, world), q (w x y z), v (m/s, body), w (rad/s, body): the "
             "odometry message as published (noise included); true_p (m, world); ref_p: what the "
             "controller flies (m, world); est_f (N, body): wrench/estimate\n"
             "t_ns,p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z,w_x,w_y,w_z,true_p_x,true_p_y,true_p_z,ref_p_x,ref_p_y,"
             "ref_p_z,est_f_x,est_f_y,est_f_z\n";
    trace.precision(17);
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  RunTiming timing;
  const int64_t n = runScenario(sc, [&](const StateSample& s) {
    if (trace) {
      const auto& o = s.odometry;
      trace << s.t_ns << "," << o.p_W.x() << "," << o.p_W.y() << "," << o.p_W.z() << "," << o.q_W_B.w() << ","
            << o.q_W_B.x() << "," << o.q_W_B.y() << "," << o.q_W_B.z() << "," << o.v_B.x() << "," << o.v_B.y()
            << "," << o.v_B.z() << "," << o.omega_B.x() << "," << o.omega_B.y() << "," << o.omega_B.z() << ","
            << s.truth.p_W.x() << "," << s.truth.p_W.y() << "," << s.truth.p_W.z() << "," << s.reference.p_W.x()
            << "," << s.reference.p_W.y() << "," << s.reference.p_W.z() << "," << s.estimate_B.force_B.x() << ","
            << s.estimate_B.force_B.y() << "," << s.estimate_B.force_B.z() << "\n";
    }
    return true;
  }, &timing);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double sim_s = 1e-9 * static_cast<double>(sc.period_ns) * static_cast<double>(n - 1);
  const double per = timing.periods ? 1e6 / static_cast<double>(timing.periods) : 0.0;
  std::printf("aerial_phri_batch run: %lld states, %.3f s sim in %.3f s wall (%.3f s CPU): %.0fx real time "
              "(%.0fx of CPU time) on one core; per %.0f ms period: physics %.2f us, state + participants %.2f us%s\n",
              static_cast<long long>(n), sim_s, wall, cpu, wall > 0 ? sim_s / wall : 0.0, cpu > 0 ? sim_s / cpu : 0.0,
              1e3 * sim_s / std::max<int64_t>(1, n - 1), per * timing.physics_s, per * timing.participants_s,
              trace ? " (and the trace written)" : "");
  return 0;
}

int sweep(const ScenarioOptions& base, const TrialRanges& ranges, size_t runs, unsigned threads,
          const std::string& out_path) {
  if (out_path.empty()) throw std::runtime_error("sweep needs --out FILE.csv");
  std::ofstream out(out_path);
  if (!out) throw std::runtime_error("cannot write " + out_path);
  // The files are read once (a bad one fails here, not in N threads); each run copies it.
  const Scenario scenario = loadScenario(base);
  std::vector<TrialResult> results(runs);
  std::atomic<size_t> next{0}, done{0};
  std::mutex error_mutex;
  std::string first_error;
  const auto wall0 = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (size_t i = next++; i < runs; i = next++) {
      try {
        results[i] = runTrial(scenario, ranges, i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = "run " + std::to_string(i) + ": " + e.what();
        next = runs;
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker);
  while (done < runs && first_error.empty()) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::cerr << progressBar(done, runs, el) << std::flush;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::cerr << progressBar(done, runs, wall) << "\n";
  if (!first_error.empty()) throw std::runtime_error(first_error);
  writeTrialCsv(out, results);
  double sim_total = 0.0;
  for (const TrialResult& r : results) sim_total += r.sim_time;
  std::printf("aerial_phri_batch sweep: %zu runs, %.0f s sim in %.2f s wall on %u threads: %.0fx real time "
              "in all, %.0fx per thread; %s\n",
              runs, sim_total, wall, threads, sim_total / wall, sim_total / wall / threads, out_path.c_str());
  printTrialSummary(results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || (std::string(argv[1]) != "run" && std::string(argv[1]) != "sweep")) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const bool is_sweep = std::string(argv[1]) == "sweep";
  ScenarioOptions so;
  so.pkg_dir = AERIAL_PHRI_SOURCE_DIR;
  TrialRanges ranges;
  size_t runs = 100;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string out_path, trace_path;
  if (is_sweep) so = sweepScenarioDefaults(so);  // push_trial.h, shared with the Python API
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string key = argv[i];
      if (key == "-h" || key == "--help") {
        std::fputs(kUsage, stdout);
        return 0;
      }
      if (i + 1 >= argc) throw std::runtime_error(key + " needs a value");
      const std::string v = argv[++i];
      if (key == "--pkg") so.pkg_dir = v;
      else if (key == "--vehicle") so.vehicle = v;
      else if (key == "--law") so.law = v;
      else if (key == "--timeline") so.timeline_file = v;
      else if (key == "--pushes") so.pushes_file = v;
      else if (key == "--observer") so.observer = v;
      else if (key == "--admittance") so.admittance = parseBool(v, key);
      else if (key == "--compliant") so.compliant = parseBool(v, key);
      else if (key == "--disturbance-feedback") so.disturbance_feedback = parseBool(v, key);
      else if (key == "--noise") so.noise = parseBool(v, key);
      else if (key == "--seed") so.noise_seed = parseCount(v, key, 0, kMaxSeed);
      else if (key == "--duration") so.duration = parseDouble(v, key);
      else if (key == "--hover") so.start_hovering = parseBool(v, key);
      else if (key == "--tare-at") so.tare_at = parseDouble(v, key);
      else if (key == "--envelope-fit") so.envelope_fit = parseBool(v, key);
      else if (key == "--envelope-share") so.envelope_share = parseDouble(v, key);
      else if (key == "--haptic-environment") so.haptic_environment = v;
      else if (key == "--hand") so.hand = v;
      else if (key == "--hand-stiffness") so.hand_stiffness = parseDouble(v, key);
      else if (key == "--hand-damping") so.hand_damping = parseDouble(v, key);
      else if (key == "--hand-rotational-stiffness") so.hand_rotational_stiffness = parseDouble(v, key);
      else if (key == "--hand-rotational-damping") so.hand_rotational_damping = parseDouble(v, key);
      else if (key == "--trace" && !is_sweep) trace_path = v;
      else if (key == "--set") {  // node/key=value, as a launch file's <param> over the YAML
        const size_t eq = v.find('=');
        if (eq == std::string::npos || eq == 0)
          throw std::runtime_error("--set must be <node>/<key>=<value>, e.g. admittance/stiffness=[20,20,20,1,1,1], got `" +
                                   v + "`");
        so.overrides[v.substr(0, eq)] = v.substr(eq + 1);
      }
      else if (key == "--model-scale") {
        ranges.model_scale = parseRange(v, key);
        so.model_scale = ranges.model_scale.min;
      } else if (is_sweep && key == "--runs") runs = parseCount(v, key, 1, kMaxRuns);
      else if (is_sweep && key == "--threads") threads = static_cast<unsigned>(parseCount(v, key, 1, kMaxThreads));
      else if (is_sweep && key == "--out") out_path = v;
      else if (is_sweep && key == "--force") ranges.force = parseRange(v, key);
      else if (is_sweep && key == "--direction") ranges.direction = v;
      else if (is_sweep && key == "--point-radius") ranges.point_radius = parseDouble(v, key);
      else if (is_sweep && key == "--push-start") ranges.push_start = parseRange(v, key);
      else if (is_sweep && key == "--push-duration") ranges.push_duration = parseRange(v, key);
      else if (is_sweep && key == "--sweep-seed") ranges.seed = parseCount(v, key, 0, kMaxSeed);
      else throw std::runtime_error("unknown option " + key + " (--help)");
    }
    if (ranges.direction != "sphere" && ranges.direction != "horizontal")
      throw std::runtime_error("--direction must be sphere or horizontal");
    return is_sweep ? sweep(so, ranges, runs, threads, out_path) : runOnce(so, trace_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "aerial_phri_batch: %s\n", e.what());
    return 1;
  }
}
