#include "scene/scene_keys.h"

#include <cmath>
#include <sstream>

namespace depostress {

namespace {

using K = KeyType;
using D = DefaultKind;

SceneKey key(std::string path, KeyType type, std::string unit, DefaultKind kind, std::string def, std::string meaning) {
  SceneKey k;
  k.path = std::move(path);
  k.type = type;
  k.unit = std::move(unit);
  k.default_kind = kind;
  k.default_text = std::move(def);
  k.meaning = std::move(meaning);
  return k;
}

SceneKey section(std::string path, KeyType type, std::string meaning) {
  return key(std::move(path), type, "", D::None, "", std::move(meaning));
}

SceneKey number(std::string path, std::string unit, std::string def, Range range, std::string meaning,
                DefaultKind kind = D::Literal) {
  SceneKey k = key(std::move(path), K::Number, std::move(unit), kind, std::move(def), std::move(meaning));
  k.range = range;
  return k;
}

SceneKey required(std::string path, std::string unit, Range range, std::string meaning) {
  return number(std::move(path), std::move(unit), "required", range, std::move(meaning), D::Required);
}

SceneKey integer(std::string path, std::string def, long long lo, long long hi, std::string meaning,
                 DefaultKind kind = D::Literal, KeyType type = K::Integer) {
  SceneKey k = key(std::move(path), type, "", kind, std::move(def), std::move(meaning));
  k.int_lo = lo;
  k.int_hi = hi;
  return k;
}

SceneKey boolean(std::string path, std::string def, std::string meaning) {
  return key(std::move(path), K::Boolean, "", D::Literal, std::move(def), std::move(meaning));
}

SceneKey choice(std::string path, std::string def, std::vector<std::string> options, std::string meaning,
                DefaultKind kind = D::Literal) {
  SceneKey k = key(std::move(path), K::Choice, "", kind, std::move(def), std::move(meaning));
  k.choices = std::move(options);
  return k;
}

SceneKey vector(std::string path, KeyType type, std::string unit, std::string def, std::string meaning,
                DefaultKind kind = D::Literal) {
  return key(std::move(path), type, std::move(unit), kind, std::move(def), std::move(meaning));
}

constexpr long long kSeedMax = 1LL << 62;

std::vector<SceneKey> build_table() {
  const Range pos = Range::positive(), nonneg = Range::non_negative(), any = Range::any();
  const Range poisson = Range::open(-1.0, 0.5);
  return {
      section("simulation", K::Table, "Simulated time, gravity and the base seed."),
      number("simulation.duration", "s", "2.0", pos, "simulated time"),
      vector("simulation.gravity", K::Vector3, "m/s²", "[0.0, 0.0, -9.81]", "gravity vector (world frame, z up)"),
      integer("simulation.seed", "1", 0, kSeedMax, "base seed; realization k uses `realizations.seeds[k]` or seed + k"),

      section("sources", K::TableArray,
              "One `[[sources]]` table per particle source; at least one is required. `type` says which keys "
              "apply: the RSA-cylinder keys (`count` ... `max_attempts`) or the nozzle keys (`position` ... "
              "`path_velocity`); a key of the other type is refused. An RSA count whose volume fraction in the "
              "radius-padded cylinder exceeds 0.36 is refused (RSA jams near 0.38); a count that still cannot be "
              "placed in `max_attempts` stops the run with exit 2."),
      key("sources[].name", K::Text, "", D::Computed, "\"source<k>\"", "label"),
      choice("sources[].type", "\"rsa_cylinder\"", {"rsa_cylinder", "nozzle"},
             "placement: random sequential addition in a cylinder, or a continuous nozzle"),
      choice("sources[].radius_distribution", "\"fixed\"", {"fixed", "uniform", "normal"}, "polydispersity"),
      number("sources[].radius", "m", "0.05", pos, "fixed radius, or the mean of `normal`"),
      number("sources[].radius_min", "m", "0.5 × radius", pos,
             "lower end of `uniform`, truncation of `normal` (not with `fixed`)", D::Computed),
      number("sources[].radius_max", "m", "1.5 × radius", pos,
             "upper end (must exceed `radius_min`; not with `fixed`)", D::Computed),
      number("sources[].radius_std", "m", "0.1 × radius", nonneg, "standard deviation of the truncated normal (`normal` only)",
             D::Computed),
      number("sources[].density", "kg/m³", "2000.0", pos, "particle density (a choice: docs/MODEL.md)"),
      number("sources[].temperature", "K", "500.0", pos, "fixed particle temperature θ_i (thermal softening)"),
      number("sources[].charge", "C", "0.0", any, "charge q (Lorentz force, near-field charge scaling)"),
      number("sources[].magnetic_gamma", "J/T²", "0.0", any, "γ of the magnetic force ∇(γ B·B)"),
      integer("sources[].identifier", "1", -1, 1, "c_i = 1 or -1 of the near-field coefficients (47); 0 is refused"),
      integer("sources[].count", "required (rsa_cylinder); 1000000 (nozzle)", 1, 50'000'000,
              "number of particles Np (nozzle: the most it emits)", D::Computed),
      vector("sources[].center", K::Vector2, "m", "[0.0, 0.0]", "RSA cylinder axis (x, y)"),
      number("sources[].cylinder_radius", "m", "0.45", nonneg, "RSA: centres lie within this distance of the axis"),
      number("sources[].z_min", "m", "0.1", any, "RSA: lowest centre height (world z)"),
      number("sources[].z_max", "m", "6.0", any, "RSA: highest centre height (must not be below `z_min`)"),
      vector("sources[].velocity", K::Vector3, "m/s", "[0.0, 0.0, 0.0]", "RSA: uniform initial velocity (deposition speed)"),
      integer("sources[].max_attempts", "1000000", 1, 2'000'000'000, "RSA: tries before the run stops with exit 2"),
      vector("sources[].position", K::Vector3, "m", "[0.0, 0.0, 1.0]", "nozzle: exit centre"),
      vector("sources[].direction", K::Vector3, "", "[0.0, 0.0, -1.0]", "nozzle: axis (normalized on read; not zero)"),
      number("sources[].exit_radius", "m", "0.1", nonneg, "nozzle: radius of the exit disc"),
      number("sources[].rate", "1/s", "100.0", pos, "nozzle: particles per second"),
      number("sources[].speed", "m/s", "1.0", nonneg, "nozzle: exit speed"),
      number("sources[].spread_deg", "deg", "0.0", Range::closed(0.0, 89.0), "nozzle: half-angle of the exit cone"),
      number("sources[].start_time", "s", "0.0", nonneg, "nozzle: start of emission"),
      number("sources[].stop_time", "s", "1e300", nonneg, "nozzle: end of emission (must exceed `start_time`)"),
      vector("sources[].path_velocity", K::Vector3, "m/s", "[0.0, 0.0, 0.0]", "nozzle: translation (a moving print head)"),

      section("contact", K::Table, "Particle-particle contact laws (docs/MODEL.md sections 2-5)."),
      choice("contact.normal_law", "\"overlap_power\"", {"overlap_power", "hertz"},
             "(7) with the Appendix-B contact area, or Hertz (44)-(45)"),
      number("contact.kp0", "N/m²", "1e7", pos, "K_p0 of (7)"),
      number("contact.pp", "", "2.0", Range::closed(1.0, 10.0), "exponent p_p of (7) (also of the wall law)"),
      number("contact.c_cd", "", "1e5", nonneg, "contact dissipation c_cd of (10); 0 removes the law"),
      number("contact.particle_youngs", "Pa", "1e9", pos, "particle Young's modulus (Hertz only)"),
      number("contact.particle_poisson", "", "0.3", poisson, "particle Poisson ratio (Hertz only)"),
      section("contact.thermal", K::Table, "Thermal softening (35)-(37)."),
      boolean("contact.thermal.enabled", "false", "switch thermal softening on"),
      number("contact.thermal.a", "", "1.0", nonneg, "softening exponent a"),
      number("contact.thermal.theta_star", "K", "500.0", pos, "reference temperature θ*"),
      number("contact.thermal.kp_lim", "N/m²", "1e6", pos, "lower bound K_p,lim of the softened stiffness"),
      section("contact.friction", K::Table, "Regularized friction (11)-(15)."),
      boolean("contact.friction.enabled", "true", "switch friction on"),
      number("contact.friction.kf", "", "1e7", nonneg, "K_f of (11)"),
      number("contact.friction.mu_s", "", "0.4", nonneg, "static coefficient μ_s"),
      number("contact.friction.mu_d", "", "0.3", nonneg, "dynamic coefficient μ_d"),
      section("contact.bonding", K::Table,
              "Bonding (16)-(17). With pb = pp a bond at least as stiff as the repulsion (K_nb ≥ K_p, or ≥ K_w "
              "at a bonding wall) is refused: bonded bodies would interpenetrate without bound."),
      boolean("contact.bonding.enabled", "false", "switch bonding on"),
      number("contact.bonding.e_star", "", "0.02", pos, "activation strain E* (a choice: docs/MODEL.md)"),
      number("contact.bonding.knb", "N/m²", "1e6", nonneg, "K_nb of (16)"),
      number("contact.bonding.pb", "", "2.0", Range::closed(1.0, 10.0), "exponent p_b of (16)"),
      number("contact.bonding.krb", "", "1e3", nonneg, "K_rb of (17)"),

      section("substrate", K::Table,
              "The substrate: the wall the particles land on and the elastic solid whose stresses are computed "
              "(docs/MODEL.md section 9, docs/layer_model.md). `stress --substrate-file` reads a file holding "
              "only this table, with the same keys and checks."),
      number("substrate.surface_z", "m", "0.0", any, "surface height at t = 0 (world z)"),
      number("substrate.kw", "N/m²", "1e9", pos, "wall stiffness K_w"),
      vector("substrate.velocity", K::Vector3, "m/s", "[0.0, 0.0, 0.0]", "constant surface velocity (a moving print bed)"),
      vector("substrate.velocity_table", K::Rows, "s, m/s", "none",
             "rows [t, vx, vy, vz], times strictly increasing, piecewise linear; overrides `velocity`", D::None),
      choice("substrate.model", "\"halfspace\"", {"halfspace", "layer", "layered"},
             "superposition on the half-space (the paper), on one elastic layer of `thickness` on a rigid base, or "
             "on a stack of `layers`"),
      number("substrate.youngs", "Pa", "70e9", pos,
             "E of the solid (Hertz wall law, FEM reference); not with `layered` (each layer has its own)"),
      number("substrate.poisson", "", "0.3", poisson, "ν of the solid (a choice: docs/MODEL.md); not with `layered`"),
      number("substrate.thickness", "m", "0.5", pos,
             "block thickness H: the layer of `layer`, the FEM block's depth, the paper scene's bottom map; "
             "evaluation points of `layer` must lie above it"),
      choice("substrate.base", "\"bonded\" (\"halfspace\" with layered)", {"halfspace", "bonded", "smooth"},
             "what lies under the layer(s): a rigid base holding them (u = 0), a rigid base without shear, or "
             "(`layered` only) an elastic half-space of `base_youngs`, `base_poisson`. A smooth base (or a "
             "frictionless interface) needs `output.load_components = \"normal\"`",
             D::Computed),
      required("substrate.base_youngs", "Pa", pos, "E of the half-space base (`layered` with base = \"halfspace\")"),
      number("substrate.base_poisson", "", "0.3", poisson, "ν of the half-space base (`layered` with base = \"halfspace\")"),
      boolean("substrate.friction", "true", "apply the contact friction law at the wall"),
      boolean("substrate.bonding", "true", "apply the contact bonding law at the wall (when bonding is enabled)"),
      section("substrate.layers", K::TableArray,
              "`[[substrate.layers]]`, top down, for `model = \"layered\"` (at least one). The top layer's "
              "`youngs` and `poisson` are the surface's (the wall law's)."),
      required("substrate.layers[].thickness", "m", pos, "layer thickness"),
      required("substrate.layers[].youngs", "Pa", pos, "layer Young's modulus"),
      number("substrate.layers[].poisson", "", "0.3", poisson, "layer Poisson ratio"),
      choice("substrate.layers[].interface", "\"bonded\"", {"bonded", "frictionless"},
             "how the layer's bottom face holds what is below (not on the last layer over a rigid base: "
             "`base` says it)"),

      section("damping", K::Table, "Interstitial damping (18)."),
      number("damping.c_e", "", "1.0", nonneg, "Stokes-like damping c_e 6πR (v_e − v); 0 removes it"),
      vector("damping.ambient_velocity", K::Vector3, "m/s", "[0.0, 0.0, 0.0]", "ambient velocity v_e"),

      section("fields", K::Table, "Electromagnetic extensions, Appendix C (46)-(48)."),
      vector("fields.electric", K::Vector3, "V/m", "[0.0, 0.0, 0.0]", "E of the Lorentz force q(E + v×B)"),
      vector("fields.magnetic", K::Vector3, "T", "[0.0, 0.0, 0.0]", "B0 (Lorentz force; base of the magnetic field)"),
      vector("fields.magnetic_gradient", K::Matrix3, "T/m", "zero matrix",
             "G in B(x) = B0 + G x, as [[a, b, c], [d, e, f], [g, h, i]]; force 2γ Gᵀ B(x)", D::Computed),
      section("fields.near_field", K::Table, "The near-field pair law (47)."),
      boolean("fields.near_field.enabled", "false", "switch the near-field law on"),
      number("fields.near_field.alpha1", "", "0.0", nonneg, "ᾱ1 of the attraction term α1 d^−β1 (toward j)"),
      number("fields.near_field.beta1", "", "2.0", Range::closed(0.0, 20.0), "β1 of the attraction term"),
      number("fields.near_field.alpha2", "", "0.0", nonneg, "ᾱ2 of the repulsion term α2 d^−β2 (away from j)"),
      number("fields.near_field.beta2", "", "1.0", Range::closed(0.0, 20.0), "β2 of the repulsion term"),
      number("fields.near_field.cutoff", "m", "0.2", pos, "zero beyond this centre distance (a choice: docs/MODEL.md)"),
      choice("fields.near_field.scaling", "\"none\"", {"none", "mass", "area", "volume", "charge"},
             "α_ij = ᾱ w_i w_j with w = c_i times 1, m, 4πR², 4/3πR³ or q"),

      section("integrator", K::Table, "The φ-scheme with adaptive steps, Appendix A (26)-(34)."),
      number("integrator.phi", "", "0.5", Range::closed(0.0, 1.0), "φ of (26)-(28)"),
      number("integrator.dt0", "s", "2.5e-4", pos, "initial step (must not exceed `dt_lim`)"),
      number("integrator.dt_lim", "s", "2.5e-4", pos, "upper bound Δt_lim of the step"),
      number("integrator.dt_min", "s", "1e-10", pos,
             "below this a non-converging step stops the run with exit 3 (must be below `dt0`)"),
      number("integrator.tol", "", "5e-4", pos, "TOL of the fixed-point iteration"),
      integer("integrator.kd", "10", 2, 1000, "K_d, the iteration budget (convergence is tested from the second iterate)"),
      number("integrator.p", "", "2.0", pos, "exponent p of Φ_K"),
      number("integrator.max_travel", "", "0.5", pos, "largest displacement per step, in radii (a choice: docs/MODEL.md)"),
      integer("integrator.max_steps", "0", 0, 1'000'000'000'000LL,
              "budget of accepted steps: a run projected beyond it stops with exit 3 (0: no budget)"),

      section("neighbors", K::Table, "Linked-cell Verlet lists."),
      number("neighbors.skin", "m", "0.02", pos, "Verlet skin"),

      section("output", K::Table,
              "Frames, the stress kernel and the evaluation sets. Set names must be unique and must not contain "
              "`/`. Depth 0 (the surface itself) is allowed only with `kernel = \"patch\"` and "
              "`load_components = \"normal\"` (exact surface stresses of each contact disc; the point kernel is "
              "singular there). On `layer`/`layered` substrates every point must lie above a rigid base, the "
              "volume needs the point kernel, and planes on a stack need the point kernel."),
      number("output.frame_interval", "s", "0.02", pos, "frames at k × interval and at the end"),
      boolean("output.particles", "true", "write the particle state per frame"),
      choice("output.kernel", "\"point\"", {"point", "patch"},
             "point loads (the paper), or each load spread over its contact disc (radius a of the contact law)"),
      choice("output.load_components", "\"all\"", {"normal", "all"},
             "superpose the normal loads only (Boussinesq; the paper's section 3.3) or add the Cerruti fields of "
             "the tangential (friction, bond) loads"),
      choice("output.patch_profile", "\"uniform\"", {"uniform", "hertz"},
             "pressure (and shear) profile over the disc, `kernel = \"patch\"`"),
      choice("output.plane_method", "\"auto\"", {"auto", "direct", "fft"},
             "planes by FFT convolution or by the direct sum (auto: FFT from 16 loads and 1024 nodes)"),
      number("output.fft_correction_radius", "grid spacings", "6.0", Range::closed(0.0, 100.0),
             "exact near field where ρ < r_c h (error against direct ≈ 3e-4 of the peak at 6, 1e-5 at 10)"),
      number("output.checkpoint_interval", "s (simulated)", "0.0", nonneg,
             "a checkpoint at the first frame after this much simulated time since the last (0: not by simulated "
             "time)"),
      number("output.checkpoint_wall_interval", "s (wall)", "600.0", nonneg,
             "a checkpoint at the first frame after this much wall time (0: not by wall time)"),
      section("output.planes", K::TableArray, "`[[output.planes]]`: node grids (edges included) at one depth."),
      key("output.planes[].name", K::Text, "", D::Computed, "\"plane<k>\"", "set name"),
      required("output.planes[].depth", "m", nonneg, "depth below the surface (0: see above)"),
      number("output.planes[].x_min", "m", "-1.0", any, "grid extent"),
      number("output.planes[].x_max", "m", "1.0", any, "grid extent (must exceed `x_min`)"),
      number("output.planes[].y_min", "m", "-1.0", any, "grid extent"),
      number("output.planes[].y_max", "m", "1.0", any, "grid extent (must exceed `y_min`)"),
      integer("output.planes[].nx", "64", 1, 8192, "nodes along x"),
      integer("output.planes[].ny", "64", 1, 8192, "nodes along y"),
      section("output.lines", K::TableArray, "`[[output.lines]]`: evenly spaced points on a segment."),
      key("output.lines[].name", K::Text, "", D::Computed, "\"line<k>\"", "set name"),
      vector("output.lines[].start", K::Vector3, "m", "[0.0, 0.0, 0.0]", "first point (x, y, depth); depths > 0"),
      vector("output.lines[].end", K::Vector3, "m", "[0.0, 0.0, 1.0]", "last point (x, y, depth)"),
      integer("output.lines[].n", "64", 2, 1'000'000, "number of points"),
      section("output.probes", K::TableArray, "`[[output.probes]]`: listed points."),
      key("output.probes[].name", K::Text, "", D::Computed, "\"probes<k>\"", "set name"),
      vector("output.probes[].points", K::Vec3List, "m", "required", "[[x, y, depth], ...]; depths > 0", D::Required),
      section("output.volume", K::Table, "The target zone Ω of the volume metric (24), midpoint cells."),
      boolean("output.volume.enabled", "false", "compute the volume metric (24)"),
      number("output.volume.x_min", "m", "-1.0", any, "extent of Ω"),
      number("output.volume.x_max", "m", "1.0", any, "extent of Ω (must exceed `x_min`)"),
      number("output.volume.y_min", "m", "-1.0", any, "extent of Ω"),
      number("output.volume.y_max", "m", "1.0", any, "extent of Ω (must exceed `y_min`)"),
      number("output.volume.depth_min", "m", "0.05", pos, "top of Ω"),
      number("output.volume.depth_max", "m", "0.5", pos, "bottom of Ω (must exceed `depth_min`)"),
      integer("output.volume.nx", "16", 1, 4096, "cells along x"),
      integer("output.volume.ny", "16", 1, 4096, "cells along y"),
      integer("output.volume.nz", "8", 1, 4096, "cells along depth"),

      section("realizations", K::Table, "Independent realizations of the same scene (an ensemble)."),
      integer("realizations.count", "1", 1, 100000, "M realizations with independent seeds"),
      integer("realizations.seeds", "[]", 0, kSeedMax, "explicit seeds, one per realization (else simulation.seed + k)",
              D::Literal, K::IntegerList),
  };
}

std::string type_name(KeyType t) {
  switch (t) {
    case K::Number: return "number";
    case K::Integer: return "integer";
    case K::Boolean: return "boolean";
    case K::Choice: return "string";
    case K::Text: return "string";
    case K::Vector2: return "[x, y]";
    case K::Vector3: return "[x, y, z]";
    case K::Matrix3: return "3×3 array";
    case K::Rows: return "array of [t, vx, vy, vz]";
    case K::Vec3List: return "array of [x, y, z]";
    case K::IntegerList: return "array of integers";
    case K::Table: return "table";
    case K::TableArray: return "array of tables";
  }
  return "";
}

std::string fmt(double x) {
  if (std::isinf(x)) return x > 0 ? "∞" : "−∞";
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string allowed(const SceneKey& k) {
  switch (k.type) {
    case K::Number: {
      const Range& r = k.range;
      const bool lo = !std::isinf(r.lo), hi = !std::isinf(r.hi);
      if (!lo && !hi) return "finite";
      if (lo && !hi) return std::string(r.lo_open ? "> " : "≥ ") + fmt(r.lo);
      if (!lo && hi) return std::string(r.hi_open ? "< " : "≤ ") + fmt(r.hi);
      return std::string(r.lo_open ? "(" : "[") + fmt(r.lo) + ", " + fmt(r.hi) + (r.hi_open ? ")" : "]");
    }
    case K::Integer:
    case K::IntegerList: return "[" + std::to_string(k.int_lo) + ", " + std::to_string(k.int_hi) + "]";
    case K::Choice: {
      std::string s;
      for (const auto& c : k.choices) s += (s.empty() ? "" : " \\| ") + ("`" + c + "`");
      return s;
    }
    case K::Boolean: return "true \\| false";
    case K::Vector2:
    case K::Vector3:
    case K::Matrix3:
    case K::Rows:
    case K::Vec3List: return "finite";
    default: return "";
  }
}

std::string cell(std::string s) {
  // A table cell: a literal `|` would end it.
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '|' && (i == 0 || s[i - 1] != '\\')) out += "\\|";
    else out += s[i];
  }
  return out;
}

}  // namespace

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> table = build_table();
  return table;
}

std::string key_pattern(std::string_view full_path) {
  std::string out;
  bool in_index = false;
  for (char c : full_path) {
    if (c == '[') in_index = true, out += '[';
    else if (c == ']') in_index = false, out += ']';
    else if (!in_index) out += c;
  }
  return out;
}

const SceneKey* find_scene_key(std::string_view full_path) {
  const std::string pattern = key_pattern(full_path);
  for (const SceneKey& k : scene_keys())
    if (k.path == pattern) return &k;
  return nullptr;
}

std::string scene_reference_markdown() {
  std::ostringstream md;
  md << "# Scene file reference\n\n"
     << "<!-- Generated by `depostress scene-reference` from the parser's key table "
        "(core/scene/scene_keys.cpp); do not edit by hand. The unit test scene_reference_up_to_date fails when "
        "this file and the table differ. -->\n\n"
     << "A scene is a TOML file (examples: paper_figures/scenes/, examples/). Every key below is optional unless "
        "its default says *required*. Unknown keys are errors (with the nearest valid name suggested), integers "
        "must be integers, NaN and infinity are refused everywhere, and every problem is reported at once as "
        "`error: FILE:LINE: section.key: what is wrong (expected ...)` with exit code 2. `--set section.key=value` "
        "(array entries as `sources[0].count`) applies the same checks. Frames, units and signs: "
        "[developer guide, conventions](developer.md#conventions); the equations: [MODEL.md](MODEL.md).\n\n"
     << "Columns: the key's path (`[]`: every entry of an array of tables), its TOML type, unit (– for none), "
        "the default the parser applies when the key is absent, the values it accepts, and what the key means.\n";
  for (const SceneKey& k : scene_keys()) {
    if (k.type == K::Table || k.type == K::TableArray) {
      const std::string heading = k.type == K::TableArray ? "[[" + k.path + "]]" : "[" + k.path + "]";
      md << "\n## `" << heading << "`\n\n" << k.meaning << "\n\n";
      md << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
      continue;
    }
    const std::string def = k.default_kind == D::None ? "none" : k.default_text;
    md << "| `" << k.path << "` | " << type_name(k.type) << " | " << (k.unit.empty() ? "–" : k.unit) << " | "
       << cell(def) << " | " << allowed(k) << " | " << cell(k.meaning) << " |\n";
  }
  return md.str();
}

}  // namespace depostress
