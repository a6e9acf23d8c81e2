#include "scene/scene_parser.h"

#include "scene/scene_keys.h"
#include "scene/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace depostress {

namespace {

// ---- --set overrides -------------------------------------------------------------------------

struct PathSegment {
  std::string key;
  int index = -1;  // >= 0 for "key[index]"
};

bool split_path(const std::string& path, std::vector<PathSegment>& out) {
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    PathSegment seg;
    const auto lb = part.find('[');
    if (lb != std::string::npos) {
      if (part.back() != ']') return false;
      seg.key = part.substr(0, lb);
      try {
        seg.index = std::stoi(part.substr(lb + 1, part.size() - lb - 2));
      } catch (...) {
        return false;
      }
      if (seg.index < 0) return false;
    } else {
      seg.key = part;
    }
    if (seg.key.empty()) return false;
    out.push_back(seg);
  }
  return !out.empty();
}

void apply_override(toml::table& root, const std::string& arg, ErrorSink& errors) {
  auto fail = [&](const std::string& what) {
    errors.add_line("error: --set:1: " + arg + ": " + what);
  };
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) return fail("expected section.key=value");
  const std::string path = arg.substr(0, eq);
  const std::string value_text = arg.substr(eq + 1);
  std::vector<PathSegment> segs;
  if (!split_path(path, segs)) return fail("malformed key path (expected section.key or section.list[0].key)");

  // Parse the value as a TOML value; a bare word that is not TOML becomes a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text, std::string_view("--set"));
  } catch (const toml::parse_error&) {
    parsed = toml::parse("v = \"\"", std::string_view("--set"));
    parsed.insert_or_assign("v", value_text);
  }
  toml::node* value = parsed.get("v");

  toml::table* t = &root;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const bool last = s + 1 == segs.size();
    const PathSegment& seg = segs[s];
    if (seg.index >= 0) {
      toml::array* a = t->get(seg.key) ? t->get(seg.key)->as_array() : nullptr;
      if (!a || seg.index >= static_cast<int>(a->size()))
        return fail("no entry " + seg.key + "[" + std::to_string(seg.index) + "] in the scene");
      toml::table* next = a->get(seg.index)->as_table();
      if (!next) return fail(seg.key + "[" + std::to_string(seg.index) + "] is not a table");
      if (last) return fail("cannot replace a whole table entry");
      t = next;
      continue;
    }
    if (last) {
      t->insert_or_assign(seg.key, std::move(*value));
      return;
    }
    toml::node* child = t->get(seg.key);
    if (!child) {
      auto [it, ok] = t->insert(seg.key, toml::table{});
      (void)ok;
      child = &it->second;
    }
    if (!child->is_table()) return fail(seg.key + " is not a table");
    t = child->as_table();
  }
}

// ---- sections ------------------------------------------------------------------------------

void read_simulation(TableReader r, SimulationParams& p) {
  p.duration = r.number("duration", p.duration);
  p.gravity = r.vec3("gravity", p.gravity);
  p.seed = static_cast<std::uint64_t>(r.integer("seed", static_cast<long long>(p.seed)));
  r.finish();
}

void read_radius(TableReader& r, RadiusSpec& spec, ErrorSink& errors) {
  const std::string dist = r.choice("radius_distribution", "fixed");
  spec.distribution = dist == "uniform" ? RadiusDistribution::Uniform
                      : dist == "normal" ? RadiusDistribution::Normal
                                         : RadiusDistribution::Fixed;
  spec.value = r.number("radius", 0.05);
  if (spec.distribution == RadiusDistribution::Fixed) return;
  spec.min = r.number("radius_min", spec.value * 0.5);
  spec.max = r.number("radius_max", spec.value * 1.5);
  if (spec.distribution == RadiusDistribution::Normal)
    spec.std = r.number("radius_std", 0.1 * spec.value);
  if (spec.max <= spec.min)
    errors.add(r.where(), r.path() + ".radius_max", "must exceed radius_min (expected radius_min < radius_max)");
}

void read_source(TableReader r, SourceParams& s, int index, ErrorSink& errors) {
  s.name = r.text("name", "source" + std::to_string(index));
  const std::string type = r.choice("type", "rsa_cylinder");
  s.type = type == "nozzle" ? SourceType::Nozzle : SourceType::RsaCylinder;
  read_radius(r, s.radius, errors);
  s.density = r.number("density", s.density);
  s.temperature = r.number("temperature", s.temperature);
  s.charge = r.number("charge", s.charge);
  s.magnetic_gamma = r.number("magnetic_gamma", s.magnetic_gamma);
  s.identifier = static_cast<int>(r.integer("identifier", s.identifier));
  if (s.identifier == 0) errors.add(r.where("identifier"), r.path() + ".identifier", "must be 1 or -1 (the sign c_i of (47))");
  if (s.type == SourceType::RsaCylinder) {
    if (!r.has("count")) {
      errors.add(r.where(), r.path() + ".count", "missing required key (expected an integer Np > 0)");
    }
    s.count = static_cast<int>(r.integer("count", 1));
    s.center = r.vec2("center", s.center);
    s.cylinder_radius = r.number("cylinder_radius", s.cylinder_radius);
    s.z_min = r.number("z_min", s.z_min);
    s.z_max = r.number("z_max", s.z_max);
    s.velocity = r.vec3("velocity", s.velocity);
    s.max_attempts = static_cast<int>(r.integer("max_attempts", s.max_attempts));
    if (s.z_max < s.z_min)
      errors.add(r.where(), r.path() + ".z_max", "must not be below z_min (expected z_min <= z_max)");
    // RSA jams near a volume fraction of 0.38 (Widom/Feder); refuse what cannot be placed.
    const double rr = s.radius.distribution == RadiusDistribution::Fixed ? s.radius.value : 0.5 * (s.radius.min + s.radius.max);
    const double box = M_PI * std::pow(s.cylinder_radius + rr, 2) * (s.z_max - s.z_min + 2.0 * rr);
    const double fraction = s.count * 4.0 / 3.0 * M_PI * rr * rr * rr / box;
    if (s.count >= 20 && fraction > 0.36) {  // a statistical limit: meaningless for a handful
      std::ostringstream m;
      m << "requests a volume fraction of " << fraction
        << " in its cylinder (expected below RSA's jamming limit, ~0.36 here: fewer particles or a larger cylinder)";
      errors.add(r.where(), r.path() + ".count", m.str());
    }
  } else {
    s.position = r.vec3("position", s.position);
    s.direction = r.vec3("direction", s.direction);
    s.exit_radius = r.number("exit_radius", s.exit_radius);
    s.rate = r.number("rate", s.rate);
    s.speed = r.number("speed", s.speed);
    s.spread_deg = r.number("spread_deg", s.spread_deg);
    s.start_time = r.number("start_time", s.start_time);
    s.stop_time = r.number("stop_time", s.stop_time);
    s.path_velocity = r.vec3("path_velocity", s.path_velocity);
    s.count = static_cast<int>(r.integer("count", 1'000'000));
    if (s.direction.norm() == 0.0)
      errors.add(r.where(), r.path() + ".direction", "must not be the zero vector");
    else
      s.direction.normalize();
    if (s.stop_time <= s.start_time)
      errors.add(r.where(), r.path() + ".stop_time", "must exceed start_time");
  }
  r.finish();
}

void read_contact(TableReader r, ContactParams& c) {
  const std::string law = r.choice("normal_law", "overlap_power");
  c.normal_law = law == "hertz" ? NormalLaw::Hertz : NormalLaw::OverlapPower;
  c.kp0 = r.number("kp0", c.kp0);
  c.pp = r.number("pp", c.pp);
  c.c_cd = r.number("c_cd", c.c_cd);
  c.particle_youngs = r.number("particle_youngs", c.particle_youngs);
  c.particle_poisson = r.number("particle_poisson", c.particle_poisson);
  {
    TableReader t = r.sub("thermal");
    c.thermal.enabled = t.boolean("enabled", c.thermal.enabled);
    c.thermal.a = t.number("a", c.thermal.a);
    c.thermal.theta_star = t.number("theta_star", c.thermal.theta_star);
    c.thermal.kp_lim = t.number("kp_lim", c.thermal.kp_lim);
    t.finish();
  }
  {
    TableReader f = r.sub("friction");
    c.friction.enabled = f.boolean("enabled", c.friction.enabled);
    c.friction.kf = f.number("kf", c.friction.kf);
    c.friction.mu_s = f.number("mu_s", c.friction.mu_s);
    c.friction.mu_d = f.number("mu_d", c.friction.mu_d);
    f.finish();
  }
  {
    TableReader b = r.sub("bonding");
    c.bonding.enabled = b.boolean("enabled", c.bonding.enabled);
    c.bonding.e_star = b.number("e_star", c.bonding.e_star);
    c.bonding.knb = b.number("knb", c.bonding.knb);
    c.bonding.pb = b.number("pb", c.bonding.pb);
    c.bonding.krb = b.number("krb", c.bonding.krb);
    b.finish();
  }
  r.finish();
}

void read_substrate(TableReader r, SubstrateParams& s, ErrorSink& errors) {
  s.surface_z = r.number("surface_z", s.surface_z);
  s.kw = r.number("kw", s.kw);
  s.velocity = r.vec3("velocity", s.velocity);
  for (const auto& row : r.rows("velocity_table", 4))
    s.velocity_table.push_back({row[0], Vec3(row[1], row[2], row[3])});
  for (std::size_t k = 1; k < s.velocity_table.size(); ++k)
    if (s.velocity_table[k].time <= s.velocity_table[k - 1].time) {
      errors.add(r.where(), r.path() + ".velocity_table", "times must increase strictly row by row");
      break;
    }
  s.model = r.choice("model", s.model);
  if (s.model == "layered") {
    // The surface material is the top layer's: youngs and poisson belong to the layers.
    for (const char* key : {"youngs", "poisson"})
      if (r.has(key) && (r.consume(key), true))
        errors.add(r.where(key), r.path() + "." + key,
                   "with model = \"layered\" each layer has its own youngs and poisson (the top layer's are the "
                   "surface's); remove this key");
    s.thickness = r.number("thickness", s.thickness);
    s.base = r.choice("base", "halfspace");
    if (s.base == "halfspace") {
      s.base_youngs = r.required_number("base_youngs");
      s.base_poisson = r.number("base_poisson", s.base_poisson);
    }
    std::vector<TableReader> layers = r.array_of_tables("layers");
    if (layers.empty())
      errors.add(r.where("layers"), r.path() + ".layers",
                 "model = \"layered\" needs at least one [[substrate.layers]] table (thickness, youngs, poisson, "
                 "interface), top down");
    for (std::size_t k = 0; k < layers.size(); ++k) {
      TableReader& l = layers[k];
      SubstrateLayerParams p;
      p.thickness = l.required_number("thickness");
      p.youngs = l.required_number("youngs");
      p.poisson = l.number("poisson", p.poisson);
      const bool last_on_rigid = k + 1 == layers.size() && s.base != "halfspace";
      if (last_on_rigid && l.has("interface") && (l.consume("interface"), true))
        errors.add(l.where("interface"), l.path() + ".interface",
                   "the last layer's bottom face is the rigid base: substrate.base = \"bonded\" or \"smooth\" says how "
                   "it holds the layer; remove this key");
      p.frictionless = !last_on_rigid && l.choice("interface", "bonded") == "frictionless";
      l.finish();
      s.layers.push_back(p);
    }
    if (!s.layers.empty()) s.youngs = s.layers.front().youngs, s.poisson = s.layers.front().poisson;
  } else {
    s.poisson = r.number("poisson", s.poisson);
    s.youngs = r.number("youngs", s.youngs);
    s.thickness = r.number("thickness", s.thickness);
    s.base = r.choice("base", s.base, {"bonded", "smooth"});  // the table's "halfspace" is layered's only
  }
  s.friction = r.boolean("friction", s.friction);
  s.bonding = r.boolean("bonding", s.bonding);
  r.finish();
}

void read_damping(TableReader r, DampingParams& d) {
  d.c_e = r.number("c_e", d.c_e);
  d.ambient_velocity = r.vec3("ambient_velocity", d.ambient_velocity);
  r.finish();
}

void read_fields(TableReader r, FieldParams& f) {
  f.electric = r.vec3("electric", f.electric);
  f.magnetic = r.vec3("magnetic", f.magnetic);
  f.magnetic_gradient = r.mat3("magnetic_gradient", f.magnetic_gradient);
  {
    TableReader n = r.sub("near_field");
    NearFieldParams& p = f.near_field;
    p.enabled = n.boolean("enabled", p.enabled);
    p.alpha1 = n.number("alpha1", p.alpha1);
    p.beta1 = n.number("beta1", p.beta1);
    p.alpha2 = n.number("alpha2", p.alpha2);
    p.beta2 = n.number("beta2", p.beta2);
    p.cutoff = n.number("cutoff", p.cutoff);
    const std::string sc = n.choice("scaling", "none");
    p.scaling = sc == "mass"     ? NearFieldScaling::Mass
                : sc == "area"   ? NearFieldScaling::Area
                : sc == "volume" ? NearFieldScaling::Volume
                : sc == "charge" ? NearFieldScaling::Charge
                                 : NearFieldScaling::None;
    n.finish();
  }
  r.finish();
}

// With pb = pp the bond (16) and the contact repulsion (7) (or the wall law) have the same strain
// dependence: a bond at least as stiff as the repulsion pulls bonded bodies together at every
// strain, without an equilibrium, and they interpenetrate until the step size collapses. Refused
// here rather than found out after hours of tiny steps.
void check_bond_balance(const Scene& s, const toml::table& root, ErrorSink& errors) {
  const ContactParams& c = s.contact;
  if (!c.bonding.enabled || c.normal_law != NormalLaw::OverlapPower || c.bonding.pb != c.pp) return;
  toml::source_region where;
  where.begin.line = 1;
  if (const toml::node* n = root.at_path("contact.bonding.knb").node()) where = n->source();
  double kp_min = c.kp0;
  if (c.thermal.enabled)
    for (const SourceParams& src : s.sources)
      kp_min = std::min(kp_min, std::max(c.kp0 * std::exp(-c.thermal.a * (src.temperature / c.thermal.theta_star - 1.0)),
                                         c.thermal.kp_lim));
  std::ostringstream m;
  if (c.bonding.knb >= kp_min) {
    m << "the bond (16) outweighs the contact repulsion (7) at every strain (K_nb = " << c.bonding.knb
      << " >= K_p = " << kp_min << " with pb = pp): bonded particles would interpenetrate without bound (expected "
      << "K_nb < K_p, or pb != pp)";
    errors.add(where, "contact.bonding.knb", m.str());
  } else if (s.substrate.bonding && c.bonding.knb >= s.substrate.kw) {
    m << "the bond (16) outweighs the wall repulsion at every strain (K_nb = " << c.bonding.knb
      << " >= substrate.kw = " << s.substrate.kw << " with pb = pp): bonded particles would sink through the "
      << "substrate (expected K_nb < K_w, or substrate.bonding = false)";
    errors.add(where, "contact.bonding.knb", m.str());
  }
}

// The layered models ("layer": one layer on a rigid base; "layered": a stack): every evaluation
// point above a rigid base, and no tangential loads where nothing below holds them horizontally
// (a smooth base or a frictionless interface: the layers above would slide, and their 1/r
// membrane field has no periodic image bound the FFT planes could use).
void check_layer(const Scene& s, const toml::table& root, ErrorSink& errors) {
  const bool layer = s.substrate.model == "layer", layered = s.substrate.model == "layered";
  if (!layer && !layered) return;
  auto where = [&](const std::string& path) {
    toml::source_region w;
    w.begin.line = 1;
    if (const toml::node* n = root.at_path(path).node()) w = n->source();
    return w;
  };
  const bool rigid = layer || s.substrate.base != "halfspace";
  double h = s.substrate.thickness;
  if (layered) {
    h = 0.0;
    for (const SubstrateLayerParams& l : s.substrate.layers) h += l.thickness;
  }
  const std::string beyond = layer ? "lies below the layer's base (substrate.model = \"layer\": expected depth <= "
                                     "substrate.thickness = " + std::to_string(h) + " m)"
                                   : "lies below the rigid base (substrate.base = \"" + s.substrate.base +
                                         "\": expected depth <= the layers' total thickness " + std::to_string(h) + " m)";
  if (rigid) {
    for (std::size_t k = 0; k < s.output.planes.size(); ++k)
      if (s.output.planes[k].depth > h) {
        const std::string key = "output.planes[" + std::to_string(k) + "].depth";
        errors.add(where(key), key, beyond);
      }
    for (std::size_t k = 0; k < s.output.lines.size(); ++k)
      if (s.output.lines[k].start.z() > h || s.output.lines[k].end.z() > h) {
        const std::string key = "output.lines[" + std::to_string(k) + "]";
        errors.add(where(key), key, beyond);
      }
    for (std::size_t k = 0; k < s.output.probes.size(); ++k)
      for (const Vec3& q : s.output.probes[k].points)
        if (q.z() > h) {
          const std::string key = "output.probes[" + std::to_string(k) + "].points";
          errors.add(where(key), key, beyond);
          break;
        }
    if (s.output.volume.enabled && s.output.volume.depth_max > h)
      errors.add(where("output.volume.depth_max"), "output.volume.depth_max", beyond);
  }
  const std::string model = "substrate.model = \"" + s.substrate.model + "\"";
  // The point kernel's correction is tabulated once per run (substrate/layer_kernels.h,
  // stack_kernels.h); the patch kernels' correction is evaluated point by point by Hankel
  // integrals, too slow for a volume (and, on a stack, for planes).
  if (s.output.volume.enabled && s.output.kernel == KernelKind::Patch)
    errors.add(where("output.volume.enabled"), "output.volume.enabled",
               "the volume metric (24) on a layered substrate is available with the point kernel only (the patch "
               "kernels' layer correction is evaluated point by point, too slow for a volume); expected "
               "output.kernel = \"point\" or output.volume.enabled = false with " + model);
  if (layered && s.output.kernel == KernelKind::Patch)
    for (std::size_t k = 0; k < s.output.planes.size(); ++k) {
      const std::string key = "output.planes[" + std::to_string(k) + "]";
      errors.add(where(key), key,
                 "planes of patch loads on a stack of layers are not available (the patch correction is evaluated "
                 "point by point); expected output.kernel = \"point\", or lines and probes, with " + model);
      break;
    }
  if (s.output.load_components == LoadComponents::All) {
    std::string why;
    if (s.substrate.base == "smooth") why = "a smooth base carries no shear";
    for (std::size_t k = 0; layered && k < s.substrate.layers.size() && why.empty(); ++k)
      if (s.substrate.layers[k].frictionless)
        why = "the frictionless interface under layer " + std::to_string(k + 1) + " carries no shear";
    if (!why.empty())
      errors.add(where(s.substrate.base == "smooth" ? "substrate.base" : "substrate.layers"),
                 s.substrate.base == "smooth" ? "substrate.base" : "substrate.layers",
                 why + ": nothing holds the layers above it horizontally, so tangential loads would make them slide "
                 "(their 1/r membrane field has no bound the planes could use); expected "
                 "output.load_components = \"normal\"" + std::string(layer ? ", or base = \"bonded\"" : ""));
  }
}

void read_integrator(TableReader r, IntegratorParams& p, ErrorSink& errors) {
  p.phi = r.number("phi", p.phi);
  p.dt0 = r.number("dt0", p.dt0);
  p.dt_lim = r.number("dt_lim", p.dt_lim);
  p.dt_min = r.number("dt_min", p.dt_min);
  p.tol = r.number("tol", p.tol);
  // Convergence is tested from the second iterate on (docs/MODEL.md "Integrator details"): K_d >= 2.
  p.kd = static_cast<int>(r.integer("kd", p.kd));
  p.p = r.number("p", p.p);
  p.max_travel = r.number("max_travel", p.max_travel);
  p.max_steps = r.integer("max_steps", p.max_steps);
  if (p.dt0 > p.dt_lim) errors.add(r.where(), r.path() + ".dt0", "must not exceed dt_lim (expected dt0 <= dt_lim)");
  if (p.dt_min >= p.dt0) errors.add(r.where(), r.path() + ".dt_min", "must be below dt0 (expected dt_min < dt0)");
  r.finish();
}

void read_extent(TableReader& r, double& x_min, double& x_max, double& y_min, double& y_max, ErrorSink& errors) {
  x_min = r.number("x_min", x_min);
  x_max = r.number("x_max", x_max);
  y_min = r.number("y_min", y_min);
  y_max = r.number("y_max", y_max);
  if (x_max <= x_min) errors.add(r.where(), r.path() + ".x_max", "must exceed x_min");
  if (y_max <= y_min) errors.add(r.where(), r.path() + ".y_max", "must exceed y_min");
}

void read_output(TableReader r, OutputParams& o, ErrorSink& errors) {
  o.frame_interval = r.number("frame_interval", o.frame_interval);
  o.particles = r.boolean("particles", o.particles);
  o.kernel = r.choice("kernel", "point") == "patch" ? KernelKind::Patch : KernelKind::Point;
  o.load_components =
      r.choice("load_components", "all") == "normal" ? LoadComponents::Normal : LoadComponents::All;
  o.patch_profile = r.choice("patch_profile", o.patch_profile);
  o.plane_method = r.choice("plane_method", o.plane_method);
  o.fft_correction_radius = r.number("fft_correction_radius", o.fft_correction_radius);
  o.checkpoint_interval = r.number("checkpoint_interval", o.checkpoint_interval);
  o.checkpoint_wall_interval = r.number("checkpoint_wall_interval", o.checkpoint_wall_interval);
  // Depth 0 (the surface itself) has exact patch stresses for normal loads only
  // (substrate/patch_surface.h); the point kernel is singular there.
  const bool surface_allowed = o.kernel == KernelKind::Patch && o.load_components == LoadComponents::Normal;
  const std::string surface_rule =
      "depth 0 (the surface) needs output.kernel = \"patch\" and output.load_components = \"normal\" "
      "(expected > 0 otherwise: the point kernel is singular at the surface)";
  const auto depth_ok = [&](double d) { return d > 0.0 || (d == 0.0 && surface_allowed); };
  std::set<std::string> names;
  auto unique_name = [&](TableReader& t, const std::string& fallback) {
    std::string name = t.text("name", fallback);
    if (name.empty() || name.find('/') != std::string::npos)
      errors.add(t.where(), t.path() + ".name", "must be a non-empty name without '/'");
    if (!names.insert(name).second)
      errors.add(t.where(), t.path() + ".name", "duplicate evaluation-set name \"" + name + "\"");
    return name;
  };
  int k = 0;
  for (TableReader t : r.array_of_tables("planes")) {
    PlaneSet p;
    p.name = unique_name(t, "plane" + std::to_string(k++));
    p.depth = t.required_number("depth");
    if (p.depth == 0.0 && !surface_allowed)
      errors.add(t.where("depth"), t.path() + ".depth", surface_rule);
    read_extent(t, p.x_min, p.x_max, p.y_min, p.y_max, errors);
    p.nx = static_cast<int>(t.integer("nx", p.nx));
    p.ny = static_cast<int>(t.integer("ny", p.ny));
    t.finish();
    o.planes.push_back(p);
  }
  k = 0;
  for (TableReader t : r.array_of_tables("lines")) {
    LineSet l;
    l.name = unique_name(t, "line" + std::to_string(k++));
    l.start = t.vec3("start", l.start);
    l.end = t.vec3("end", l.end);
    l.n = static_cast<int>(t.integer("n", l.n));
    if (!depth_ok(l.start.z()) || !depth_ok(l.end.z()))
      errors.add(t.where("start"), t.path() + ".start", "depths (third entry) must be > 0; " + surface_rule);
    t.finish();
    o.lines.push_back(l);
  }
  k = 0;
  for (TableReader t : r.array_of_tables("probes")) {
    ProbeSet p;
    p.name = unique_name(t, "probes" + std::to_string(k++));
    p.points = t.vec3_list("points");
    if (p.points.empty()) errors.add(t.where(), t.path() + ".points", "missing or empty (expected [[x, y, depth], ...])");
    for (const auto& q : p.points)
      if (!depth_ok(q.z())) errors.add(t.where("points"), t.path() + ".points", "depths (third entry) must be > 0; " + surface_rule);
    t.finish();
    o.probes.push_back(p);
  }
  {
    TableReader v = r.sub("volume");
    o.volume.enabled = v.boolean("enabled", o.volume.enabled);
    read_extent(v, o.volume.x_min, o.volume.x_max, o.volume.y_min, o.volume.y_max, errors);
    o.volume.depth_min = v.number("depth_min", o.volume.depth_min);
    o.volume.depth_max = v.number("depth_max", o.volume.depth_max);
    o.volume.nx = static_cast<int>(v.integer("nx", o.volume.nx));
    o.volume.ny = static_cast<int>(v.integer("ny", o.volume.ny));
    o.volume.nz = static_cast<int>(v.integer("nz", o.volume.nz));
    if (o.volume.depth_max <= o.volume.depth_min)
      errors.add(v.where(), v.path() + ".depth_max", "must exceed depth_min");
    v.finish();
  }
  r.finish();
}

void read_realizations(TableReader r, RealizationParams& p) {
  p.count = static_cast<int>(r.integer("count", p.count));
  for (long long s : r.integer_list("seeds")) p.seeds.push_back(static_cast<std::uint64_t>(s));
  r.finish();
}

}  // namespace

// The file's TOML, or its syntax error in the scene's message form.
static toml::table parse_toml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << "error: " << file << ":" << e.source().begin.line << ": (syntax): " << e.description()
      << " (expected valid TOML)";
    throw InputError(std::vector<std::string>{s.str()});
  }
}

Scene parse_scene(std::string_view text, const std::string& file, const std::vector<std::string>& overrides) {
  ErrorSink errors(file);
  toml::table root = parse_toml(text, file);
  for (const auto& o : overrides) apply_override(root, o, errors);
  if (!errors.empty()) throw InputError(errors.lines());

  Scene scene;
  scene.file = file;
  toml::table resolved;
  TableReader top(&root, &resolved, "", errors, find_scene_key);

  read_simulation(top.sub("simulation"), scene.simulation);
  int k = 0;
  for (TableReader s : top.array_of_tables("sources")) {
    SourceParams src;
    read_source(s, src, k++, errors);
    scene.sources.push_back(src);
  }
  if (!top.has("sources"))
    errors.add(top.where(), "sources", "missing required section (expected at least one [[sources]] table)");
  read_contact(top.sub("contact"), scene.contact);
  read_substrate(top.sub("substrate"), scene.substrate, errors);
  read_damping(top.sub("damping"), scene.damping);
  read_fields(top.sub("fields"), scene.fields);
  read_integrator(top.sub("integrator"), scene.integrator, errors);
  {
    TableReader n = top.sub("neighbors");
    scene.neighbors.skin = n.number("skin", scene.neighbors.skin);
    n.finish();
  }
  read_output(top.sub("output"), scene.output, errors);
  read_realizations(top.sub("realizations"), scene.realizations);
  top.finish();
  check_bond_balance(scene, root, errors);
  check_layer(scene, root, errors);

  if (!errors.empty()) throw InputError(errors.lines());
  std::ostringstream out;
  out << resolved;
  scene.resolved_toml = out.str();
  return scene;
}

SubstrateParams parse_substrate(std::string_view text, const std::string& file) {
  ErrorSink errors(file);
  toml::table root = parse_toml(text, file);
  toml::table resolved;
  TableReader top(&root, &resolved, "", errors, find_scene_key);
  if (!top.has("substrate"))
    errors.add(top.where(), "substrate", "missing required section (expected a [substrate] table with the scene's keys)");
  Scene scene;
  read_substrate(top.sub("substrate"), scene.substrate, errors);
  top.finish();  // anything but [substrate] is refused
  if (!errors.empty()) throw InputError(errors.lines());
  return scene.substrate;
}

SubstrateParams load_substrate_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(path, ec))
    throw InputError(std::vector<std::string>{"error: " + path + ":0: (file): cannot read the substrate file"});
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_substrate(buf.str(), path);
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(std::vector<std::string>{"error: " + path + ":0: (file): cannot open the scene file"});
  // A folder opens like a file but reads as nothing, which would be reported as a scene without sources.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(std::vector<std::string>{"error: " + path + ":0: (file): cannot read the scene file (it is a folder)"});
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scene(buf.str(), path, overrides);
}

}  // namespace depostress
