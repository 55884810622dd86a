// Host side of the firmware checks (docs/firmware.md), built with the host compiler from the same
// controller sources as the target image (float, no vtolkit_app):
//   fw_host vectors OUT.cmd         a command stream: every controller configured, its states recorded
//                                   along host closed-loop runs at 250 Hz (RK4 plant in double)
//   fw_host run IN.cmd OUT.rep      execute a command stream on the host (the expected replies)
//   fw_host names                   the controllers, in id order
//   fw_host pil NAME TO FROM key=value...   processor in the loop: the plant is integrated here, the
//                                   control computed by whatever answers on the FIFOs TO/FROM (the
//                                   emulated target); then the same loop with the host's own float
//                                   controller; prints both final states, fails above the tolerance.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fw_stream.hpp"
#include "vtolkit/models/control_point.hpp"
#include "vtolkit/models/pvtol.hpp"
#include "vtolkit/models/symmetric_vtol.hpp"
#include "vtolkit/models/vtol6.hpp"

namespace {
using namespace vtolkit;
namespace fw = vtolkit::fw;

using Params = std::array<float, fw::kParamWords>;
using StateWords = std::array<float, fw::kStateWords>;
using Output = std::array<float, fw::kOutputWords>;

const std::map<std::string, int> kPvtolKeys = {
    {"c11", fw::p_c11}, {"c12", fw::p_c12}, {"c21", fw::p_c21}, {"c22", fw::p_c22}, {"d1", fw::p_d1},
    {"d2", fw::p_d2}, {"gravity", fw::p_gravity}, {"epsilon", fw::p_epsilon}, {"weight_ratio", fw::p_weight_ratio},
    {"saturation", fw::p_saturation}, {"b0", fw::p_b0}, {"c0", fw::p_c0}, {"D1", fw::p_D1}, {"D2", fw::p_D2},
    {"K", fw::p_K}};
const std::map<std::string, int> kCascade6Keys = {
    {"c11", fw::q_c1h}, {"c12", fw::q_c2h}, {"c21", fw::q_c1v}, {"c22", fw::q_c2v}, {"d1", fw::q_d1},
    {"d2", fw::q_d2}, {"gravity", fw::q_gravity}, {"mass", fw::q_mass}, {"Ixx", fw::q_Ixx}, {"Izz", fw::q_Izz},
    {"eccentricity", fw::q_eccentricity}, {"weight_ratio", fw::q_weight_ratio}, {"saturation", fw::q_saturation},
    {"b0", fw::q_b0}, {"c0", fw::q_c0}, {"D1", fw::q_D1}, {"D2", fw::q_D2}, {"K", fw::q_K},
    {"yaw_damping", fw::q_yaw_damping}, {"ref_x", fw::q_ref_x}, {"ref_y", fw::q_ref_y}, {"ref_z", fw::q_ref_z}};

[[noreturn]] void die(const std::string& m) {
  std::fprintf(stderr, "fw_host: %s\n", m.c_str());
  std::exit(2);
}

int id_of(const std::string& name) {
  for (int i = 0; i < fw::controller_count; ++i)
    if (name == fw::controller_name(i)) return i;
  die("unknown controller " + name);
}

Params nan_params() {
  Params p;
  p.fill(std::nanf(""));
  return p;
}

Params default_params(int id) {
  Params p = nan_params();
  if (!fw::is_cascade6(id)) {
    const float v[] = {1, 2, 1, 2, 1, 2, 1, 0.05f};
    std::copy(std::begin(v), std::end(v), p.begin());
    p[fw::p_weight_ratio] = std::strstr(fw::controller_name(id), "nonneg") ? 0.5f : 4.0f;
  } else {
    const float v[] = {1, 2, 1, 2, 1, 2, 9.81f, 1.0f, 0.02f, 0.01f, 0.1f};
    std::copy(std::begin(v), std::end(v), p.begin());
    p[fw::q_weight_ratio] = std::strstr(fw::controller_name(id), "nonneg") ? 0.5f : 4.0f;
    p[fw::q_yaw_damping] = 0.02f;
    p[fw::q_ref_x] = p[fw::q_ref_y] = p[fw::q_ref_z] = 0.0f;
  }
  return p;
}

// ---- the plants (double), RK4 under zero-order hold ------------------------------------------
struct Plant {
  bool six = false;
  Pvtol<double> pvtol;
  Vtol6<double> vtol6;
  std::vector<double> x;  // PVTOL: CG state (6); 6DOF: RigidBodyState (13)

  StateWords words() const {
    StateWords w{};
    for (std::size_t i = 0; i < x.size(); ++i) w[i] = static_cast<float>(x[i]);
    return w;
  }
  std::vector<double> f(const std::vector<double>& a, const Output& u) const {
    std::vector<double> d(a.size());
    if (!six) {
      const PvtolState<double> s{a[0], a[1], a[2], a[3], a[4], a[5]};
      const PvtolState<double> r = pvtol.derivative(s, PvtolInput<double>{u[0], u[1]});
      d = {r.x, r.vx, r.y, r.vy, r.theta, r.omega};
    } else {
      Vtol6Input<double> in;
      in.thrust = u[0];
      in.torque = Vec3<double>(u[1], u[2], u[3]);
      vtol6.derivative(RigidBodyState<double>::read(a.begin()), in).write(d.begin());
    }
    return d;
  }
  void step(const Output& u, double dt, int substeps) {
    const double h = dt / substeps;
    const std::size_t n = x.size();
    for (int k = 0; k < substeps; ++k) {
      auto k1 = f(x, u), t = x;
      for (std::size_t i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k1[i];
      auto k2 = f(t, u);
      for (std::size_t i = 0; i < n; ++i) t[i] = x[i] + 0.5 * h * k2[i];
      auto k3 = f(t, u);
      for (std::size_t i = 0; i < n; ++i) t[i] = x[i] + h * k3[i];
      auto k4 = f(t, u);
      for (std::size_t i = 0; i < n; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
};

Plant make_plant(int id, const Params& p) {
  Plant pl;
  pl.six = fw::is_cascade6(id);
  if (!pl.six) {
    pl.pvtol.params.gravity = p[fw::p_gravity];
    pl.pvtol.params.epsilon = p[fw::p_epsilon];
  } else {
    SymmetricVtolParams<double> v;
    v.mass = p[fw::q_mass];
    v.gravity = p[fw::q_gravity];
    v.Ixx = p[fw::q_Ixx];
    v.Izz = p[fw::q_Izz];
    v.eccentricity = p[fw::q_eccentricity];
    pl.vtol6.params = general_params(v);
  }
  return pl;
}

/// Initial CG state from control-point coordinates as the scenarios give them.
/// PVTOL: lambda_x sigma_x lambda_y sigma_y theta omega; 6DOF: lambda(3) sigma(3) roll pitch yaw w(3).
std::vector<double> initial_state(int id, const Params& p, const std::vector<double>& cp) {
  if (!fw::is_cascade6(id)) {
    const ControlPointState<double> c{cp[0], cp[1], cp[2], cp[3], cp[4], cp[5]};
    const PvtolState<double> s = to_centre_of_gravity(c, double(p[fw::p_epsilon]));
    return {s.x, s.vx, s.y, s.vy, s.theta, s.omega};
  }
  const Quaternion<double> q = quaternion_from_euler(EulerAngles<double>{cp[6], cp[7], cp[8]});
  const double c = double(p[fw::q_Ixx]) / (double(p[fw::q_mass]) * double(p[fw::q_eccentricity]));
  const RigidBodyState<double> s = cg_from_control_point(
      ControlPoint6<double>{Vec3<double>(cp[0], cp[1], cp[2]), Vec3<double>(cp[3], cp[4], cp[5])}, q,
      Vec3<double>(cp[9], cp[10], cp[11]), c);
  std::vector<double> x(RigidBodyState<double>::size);
  s.write(x.begin());
  return x;
}

// ---- streams ---------------------------------------------------------------------------------
void put_word(std::vector<unsigned char>& b, const void* w) {
  const auto* c = static_cast<const unsigned char*>(w);
  b.insert(b.end(), c, c + 4);
}
void put_i(std::vector<unsigned char>& b, std::int32_t v) { put_word(b, &v); }
void put_f(std::vector<unsigned char>& b, float v) { put_word(b, &v); }
void put_configure(std::vector<unsigned char>& b, int id, const Params& p) {
  put_i(b, fw::op_configure);
  put_i(b, id);
  for (float v : p) put_f(b, v);
}
void put_reset(std::vector<unsigned char>& b, int id, const StateWords& s) {
  put_i(b, fw::op_reset);
  put_i(b, id);
  for (float v : s) put_f(b, v);
}
void put_update(std::vector<unsigned char>& b, int id, float dt, const StateWords& s) {
  put_i(b, fw::op_update);
  put_i(b, id);
  put_f(b, dt);
  for (float v : s) put_f(b, v);
}

constexpr double kRate = 250.0;
constexpr int kSubsteps = 4;

/// One closed loop with the host's float controller; `on_update` sees each state sent.
std::vector<double> host_loop(int id, const Params& p, const std::vector<double>& x0, double duration,
                              double rate, const std::function<void(const StateWords&)>& on_update, bool* ok_all) {
  Plant pl = make_plant(id, p);
  pl.x = x0;
  const float dt = static_cast<float>(1.0 / rate);
  fw::configure(id, p.data());
  StateWords s = pl.words();
  fw::reset(id, s.data());
  *ok_all = true;
  const int steps = static_cast<int>(std::lround(duration * rate));
  for (int k = 0; k < steps; ++k) {
    s = pl.words();
    Output u{};
    if (on_update) on_update(s);
    if (!fw::update(id, s.data(), dt, u.data())) {
      *ok_all = false;
      break;
    }
    pl.step(u, 1.0 / rate, kSubsteps);
  }
  return pl.x;
}

int cmd_vectors(const char* out_path) {
  std::vector<unsigned char> b;
  const std::vector<std::vector<double>> pvtol_starts = {
      {0, 0, -1, 0, 3.141592653589793, 0}, {1, 0, 0.5, 0, 0.3, 0}, {-2, 0.5, 1, -0.5, -0.8, 0.2}};
  const std::vector<std::vector<double>> six_starts = {
      {0.6, -0.4, -1.0, 0, 0, 0, 3.0, 0.1, 0.5, 0, 0, 0}, {1, -0.5, 0.5, 0.2, 0.1, 0, 0.8, -0.3, 0.2, 0.3, -0.2, 0}};
  int updates = 0;
  for (int id = 0; id < fw::controller_count; ++id) {
    const Params p = default_params(id);
    put_configure(b, id, p);
    for (const auto& cp : fw::is_cascade6(id) ? six_starts : pvtol_starts) {
      const auto x0 = initial_state(id, p, cp);
      Plant pl = make_plant(id, p);
      pl.x = x0;
      put_reset(b, id, pl.words());
      bool ok = true;
      const float dt = static_cast<float>(1.0 / kRate);
      host_loop(id, p, x0, 2.0, kRate, [&](const StateWords& s) { put_update(b, id, dt, s); ++updates; }, &ok);
      if (!ok) std::fprintf(stderr, "fw_host: %s: host run ended by a singular command\n", fw::controller_name(id));
    }
  }
  put_i(b, fw::op_end);
  std::FILE* f = std::fopen(out_path, "wb");
  if (!f || std::fwrite(b.data(), 1, b.size(), f) != b.size() || std::fclose(f) != 0) die(std::string("cannot write ") + out_path);
  std::printf("fw_host: %d controllers, %d updates, %zu bytes -> %s\n", int(fw::controller_count), updates, b.size(), out_path);
  return 0;
}

bool fread_exact(void* ctx, void* dst, std::size_t n) { return std::fread(dst, 1, n, static_cast<std::FILE*>(ctx)) == n; }
std::FILE* g_reply = nullptr;
bool fwrite_exact(void*, const void* src, std::size_t n) { return std::fwrite(src, 1, n, g_reply) == n; }
void no_begin() {}
void no_end(std::uint32_t* i, std::uint32_t* s) { *i = 0; *s = 0; }

int cmd_run(const char* in_path, const char* out_path) {
  std::FILE* in = std::fopen(in_path, "rb");
  g_reply = std::fopen(out_path, "wb");
  if (!in || !g_reply) die("cannot open the stream files");
  const fw::StreamIo io{fread_exact, fwrite_exact, in, no_begin, no_end};
  const int status = fw::run_stream(io);
  std::fclose(in);
  if (std::fclose(g_reply) != 0) die("cannot write the replies");
  return status;
}

int cmd_pil(int argc, char** argv) {
  if (argc < 5) die("usage: fw_host pil NAME TO_FIFO FROM_FIFO key=value... (state=..., duration=, tolerance=)");
  const int id = id_of(argv[2]);
  const bool six = fw::is_cascade6(id);
  Params p = default_params(id);
  std::vector<double> cp;
  double duration = 10, tolerance = 1e-3;
  for (int i = 5; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    if (eq == std::string::npos) die("expected key=value, got " + kv);
    const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
    if (k == "state") {
      for (const char* c = v.c_str(); *c;) {
        char* end = nullptr;
        cp.push_back(std::strtod(c, &end));
        if (end == c) die("bad state " + v);
        c = *end == ',' ? end + 1 : end;
      }
    } else if (k == "duration") {
      duration = std::stod(v);
    } else if (k == "tolerance") {
      tolerance = std::stod(v);
    } else {
      const auto& keys = six ? kCascade6Keys : kPvtolKeys;
      const auto it = keys.find(k);
      if (it == keys.end()) die("unknown parameter " + k);
      p[it->second] = std::stof(v);
    }
  }
  if (cp.size() != (six ? 12u : 6u)) die("state= needs " + std::to_string(six ? 12 : 6) + " numbers");
  const auto x0 = initial_state(id, p, cp);

  // the emulated target: open in the order the image does (it reads TO first, then writes FROM)
  std::FILE* to = std::fopen(argv[3], "wb");
  std::FILE* from = to ? std::fopen(argv[4], "rb") : nullptr;
  if (!to || !from) die("cannot open the FIFOs");
  std::vector<unsigned char> b;
  Plant pl = make_plant(id, p);
  pl.x = x0;
  put_configure(b, id, p);
  put_reset(b, id, pl.words());
  const float dt = static_cast<float>(1.0 / kRate);
  const int steps = static_cast<int>(std::lround(duration * kRate));
  std::uint32_t max_insns = 0, max_stack = 0;
  bool target_ok = true;
  for (int k = 0; k < steps; ++k) {
    put_update(b, id, dt, pl.words());
    if (std::fwrite(b.data(), 1, b.size(), to) != b.size() || std::fflush(to) != 0) die("write to the target failed");
    b.clear();
    std::uint32_t r[fw::kReplyWords];
    if (std::fread(r, sizeof r, 1, from) != 1) die("the target stopped answering at step " + std::to_string(k));
    Output u;
    std::memcpy(u.data(), &r[1], sizeof u);
    max_insns = std::max(max_insns, r[1 + fw::kOutputWords]);
    max_stack = std::max(max_stack, r[2 + fw::kOutputWords]);
    if (r[0] != 1) {
      target_ok = false;
      std::fprintf(stderr, "fw_host: target reported an unusable command at step %d\n", k);
      break;
    }
    pl.step(u, 1.0 / kRate, kSubsteps);
  }
  put_i(b, fw::op_end);
  std::fwrite(b.data(), 1, b.size(), to);
  std::fclose(to);
  std::fclose(from);

  bool host_ok = true;
  const std::vector<double> xh = host_loop(id, p, x0, duration, kRate, nullptr, &host_ok);
  double diff = 0;
  for (std::size_t i = 0; i < xh.size(); ++i) diff = std::max(diff, std::abs(xh[i] - pl.x[i]));
  auto print = [](const char* what, const std::vector<double>& x) {
    std::printf("  %-7s", what);
    for (double v : x) std::printf(" %+.6f", v);
    std::printf("\n");
  };
  std::printf("fw_host pil %s: %d updates at %.0f Hz (%.1f s), target max %u instructions, %u B stack per update\n",
              argv[2], steps, kRate, duration, max_insns, max_stack);
  print("target", pl.x);
  print("host", xh);
  const bool pass = target_ok && host_ok && diff <= tolerance && std::isfinite(diff);
  std::printf("  final state max |target - host| = %.3g (tolerance %.1g): %s\n", diff, tolerance, pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "vectors") == 0) return cmd_vectors(argv[2]);
  if (argc >= 4 && std::strcmp(argv[1], "run") == 0) return cmd_run(argv[2], argv[3]);
  if (argc >= 2 && std::strcmp(argv[1], "pil") == 0) return cmd_pil(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "names") == 0) {
    for (int i = 0; i < fw::controller_count; ++i) std::printf("%s\n", fw::controller_name(i));
    return 0;
  }
  std::fprintf(stderr, "usage: fw_host vectors OUT.cmd | run IN.cmd OUT.rep | pil NAME TO FROM key=value...\n");
  return 2;
}
