// The malformed-input catalogue (issue 17): each row runs the real depostress executable (and
// depostress-fem, when it is built) on one malformed input and checks the three things docs/user-guide.md
// "Exit codes" promises for bad input: exit code 2, a message "error: FILE:LINE: key: what is
// wrong" that names the file, the key and the problem, and no output left behind. One row per
// case (INSTANTIATE_TEST_SUITE_P), so ctest lists and counts them.
#include "command_runner.h"
#include "io/hdf5_file.h"
#include "temp_dir.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
namespace h5 = depostress::h5;

namespace {

struct BadInput {
  std::string name;
  std::string command;  // the arguments; {D} is the case's own folder, {G} tests/golden
  std::vector<std::pair<std::string, std::string>> files;  // written into {D} first
  std::vector<std::string> message;                       // each must be in the output ("A||B": A or B)
  std::string must_not_exist;                             // the output the command was asked to create
  std::function<void(const fs::path&)> setup = {};        // builds binary inputs (HDF5) in {D}
  bool fem = false;                                       // runs depostress-fem instead
  bool mpi = false;                                       // the process initializes MPI (see below)
};

std::ostream& operator<<(std::ostream& o, const BadInput& c) { return o << c.name; }

std::string expand(std::string s, const fs::path& dir) {
  const std::string golden = std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden";
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{D}", dir.string()}, {"{G}", golden}})
    for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) s.replace(p, key.size(), value);
  return s;
}

const std::string kSource = "[[sources]]\ncount = 10\n";  // lines 1-2 of most scenes

// `depostress run` of one scene: no output folder may appear.
BadInput scene(std::string name, std::string toml, std::vector<std::string> message, std::string extra = "",
               std::string out = "{D}/out") {
  return {std::move(name), "run {D}/s.toml -q -o " + out + extra, {{"s.toml", std::move(toml)}}, std::move(message), out};
}

const std::string kLoads = "x,y,fx,fy,fz\n0.0,0.0,0.5,0.0,10.0\n";
const std::string kPoints = "x,y,z\n0.0,0.0,0.1\n";

// `depostress stress` of a loads and a points CSV: no output CSV may appear.
BadInput csv(std::string name, std::string loads, std::string points, std::vector<std::string> message, std::string extra = "",
             std::string out = "{D}/out.csv") {
  return {std::move(name), "stress --loads {D}/loads.csv --points {D}/points.csv -o " + out + extra,
          {{"loads.csv", std::move(loads)}, {"points.csv", std::move(points)}}, std::move(message), out};
}

// A run file made by hand with what `stress --from` reads (the scene and each frame's time and
// contact loads), so that one piece at a time can be left out or made inconsistent.
struct RunFile {
  bool scene_as_text = true;
  std::string scene = "[[sources]]\ncount = 2\n[[output.planes]]\nname = \"top\"\ndepth = 0.05\nnx = 4\nny = 4\n";
  std::string frame = "000000";
  bool time = true, loads = true;
  std::size_t position_rows = 2;  // of the 2 loads
};

void write_run(const fs::path& path, const RunFile& r) {
  h5::Handle f = h5::create_file(path.string());
  if (r.scene_as_text) h5::write_string(f.id(), "scene", r.scene);
  else h5::write_int64(f.id(), "scene", {1, 2, 3});
  h5::Handle frames = h5::create_group(f.id(), "frames");
  h5::Handle frame = h5::create_group(frames.id(), r.frame);
  if (r.time) h5::set_attribute(frame.id(), "time", 0.1);
  if (!r.loads) return;
  h5::Handle cl = h5::create_group(frame.id(), "contact_loads");
  h5::write_int64(cl.id(), "particle_id", {0, 1});
  const std::vector<double> pos{0.0, 0.0, 0.1, 0.0};
  h5::write_doubles(cl.id(), "position", std::vector<double>(pos.begin(), pos.begin() + 2 * r.position_rows), r.position_rows, 2, "m");
  h5::write_doubles(cl.id(), "force", {0.0, 0.0, 5.0, 0.1, 0.0, 3.0}, 2, 3, "N");
  h5::write_doubles(cl.id(), "contact_radius", {0.01, 0.01}, 2, 1, "m");
}

BadInput from(std::string name, RunFile r, std::vector<std::string> message) {
  return {std::move(name), "stress --from {D}/run.h5 -o {D}/out.h5", {}, std::move(message), "{D}/out.h5",
          [r](const fs::path& d) { write_run(d / "run.h5", r); }};
}

// The first `bytes` bytes of the golden run.h5 (a file cut short by a full disk or a killed copy).
void truncated_golden(const fs::path& to, std::size_t bytes) {
  std::ifstream in(std::string(DEPOSTRESS_SOURCE_DIR) + "/tests/golden/small_run.h5", std::ios::binary);
  std::string data(bytes, '\0');
  in.read(data.data(), static_cast<std::streamsize>(bytes));
  std::ofstream(to, std::ios::binary).write(data.data(), in.gcount());
}

// Locks DIR/run.lock as a run writing DIR does (pipeline/run_lock.h), for as long as this test
// process lives.
void hold_run_lock(const fs::path& dir) {
  fs::create_directories(dir);
  const int fd = ::open((dir / "run.lock").c_str(), O_RDWR | O_CREAT, 0644);
  flock l{};
  l.l_type = F_WRLCK;
  l.l_whence = SEEK_SET;
  ASSERT_EQ(::fcntl(fd, F_SETLK, &l), 0);
}

const std::string kSweepScene = "[[sources]]\ncount = 10\n[simulation]\nduration = 0.05\n";

std::vector<BadInput> catalogue() {
  std::vector<BadInput> c{
      // ---- TOML syntax ----------------------------------------------------------------------
      scene("syntax_unclosed_table_header", kSource + "[integrator\nphi = 0.5\n",
            {"error: {D}/s.toml:3: (syntax): ", "(expected valid TOML)"}),
      scene("syntax_unterminated_string", kSource + "name = \"stream\n",
            {"error: {D}/s.toml:3: (syntax): ", "(expected valid TOML)"}),
      scene("syntax_key_defined_twice", kSource + "count = 11\n", {"error: {D}/s.toml:3: (syntax): ", "count"}),
      scene("syntax_value_missing", kSource + "[simulation]\nduration =\n", {"error: {D}/s.toml:4: (syntax): "}),
      // ---- wrong types ----------------------------------------------------------------------
      scene("type_string_for_a_number", kSource + "[simulation]\nduration = \"long\"\n",
            {"error: {D}/s.toml:4: simulation.duration: wrong type: got a string (expected a number)"}),
      scene("type_float_for_an_integer", "[[sources]]\ncount = 10.5\n",
            {"error: {D}/s.toml:2: sources[0].count: wrong type: got a float (expected an integer)"}),
      scene("type_number_for_a_table", "simulation = 3\n" + kSource,
            {"error: {D}/s.toml:1: simulation: wrong type: got an integer (expected a table)"}),
      scene("type_string_for_a_boolean", kSource + "[output]\nparticles = \"yes\"\n",
            {"error: {D}/s.toml:4: output.particles: wrong type: got a string (expected true or false)"}),
      scene("type_vector_of_two_for_three", kSource + "[simulation]\ngravity = [0.0, -9.81]\n",
            {"error: {D}/s.toml:4: simulation.gravity: wrong length 2 (expected 3 numbers)"}),
      scene("type_table_for_sources", "sources = 1\n",
            {"error: {D}/s.toml:1: sources: wrong type: got an integer (expected an array of tables [[sources]])"}),
      // ---- unknown and misspelt keys --------------------------------------------------------
      scene("key_misspelt", kSource + "[integrator]\nphii = 0.5\n",
            {"error: {D}/s.toml:4: integrator.phii: unknown key (did you mean \"phi\"?)"}),
      scene("section_misspelt", kSource + "[integrater]\nphi = 0.5\n",
            {"error: {D}/s.toml:3: integrater: unknown key (did you mean \"integrator\"?)"}),
      scene("key_unknown", kSource + "[simulation]\nwibble_wobble = 1\n",
            {"error: {D}/s.toml:4: simulation.wibble_wobble: unknown key (expected one of: duration gravity seed)"}),
      scene("choice_unknown", kSource + "[contact]\nnormal_law = \"hooke\"\n",
            {"error: {D}/s.toml:4: contact.normal_law: unknown choice \"hooke\" (expected overlap_power|hertz)"}),
      scene("set_key_misspelt", kSource, {"error: --set:1: integrator.phii: unknown key (did you mean \"phi\"?)"},
            " --set integrator.phii=0.5"),
      scene("set_without_value", kSource, {"error: --set:1: integrator.phi: expected section.key=value"},
            " --set integrator.phi"),
      scene("set_entry_out_of_range", kSource, {"error: --set:1: sources[3].count=5: no entry sources[3] in the scene"},
            " --set sources[3].count=5"),
      // ---- negative / zero / NaN / inf -------------------------------------------------------
      scene("negative_radius", "[[sources]]\ncount = 10\nradius = -0.05\n",
            {"error: {D}/s.toml:3: sources[0].radius: value -0.05 is out of range (expected a number in (0, inf))"}),
      scene("zero_duration", kSource + "[simulation]\nduration = 0.0\n",
            {"error: {D}/s.toml:4: simulation.duration: value 0 is out of range (expected a number in (0, inf))"}),
      scene("zero_count", "[[sources]]\ncount = 0\n",
            {"error: {D}/s.toml:2: sources[0].count: value 0 is out of range (expected an integer in [1, 50000000])"}),
      scene("zero_density", kSource + "density = 0.0\n",
            {"error: {D}/s.toml:3: sources[0].density: value 0 is out of range (expected a number in (0, inf))"}),
      scene("negative_frame_interval", kSource + "[output]\nframe_interval = -0.02\n",
            {"error: {D}/s.toml:4: output.frame_interval: value -0.02 is out of range (expected a number in (0, inf))"}),
      scene("nan_stiffness", kSource + "[contact]\nkp0 = nan\n",
            {"error: {D}/s.toml:4: contact.kp0: value is not finite (expected a finite number)"}),
      scene("inf_duration", kSource + "[simulation]\nduration = inf\n",
            {"error: {D}/s.toml:4: simulation.duration: value is not finite (expected a finite number)"}),
      scene("minus_inf_in_a_vector", kSource + "[simulation]\ngravity = [0.0, 0.0, -inf]\n",
            {"error: {D}/s.toml:4: simulation.gravity: value is not finite (expected a finite number)"}),
      scene("nan_from_set", kSource, {"error: --set:1: substrate.kw: value is not finite (expected a finite number)"},
            " --set substrate.kw=nan"),
      // ---- phi and nu out of range ------------------------------------------------------------
      scene("phi_above_one", kSource + "[integrator]\nphi = 1.5\n",
            {"error: {D}/s.toml:4: integrator.phi: value 1.5 is out of range (expected a number in [0, 1])"}),
      scene("phi_negative", kSource + "[integrator]\nphi = -0.1\n",
            {"error: {D}/s.toml:4: integrator.phi: value -0.1 is out of range (expected a number in [0, 1])"}),
      scene("nu_one_half", kSource + "[substrate]\npoisson = 0.5\n",
            {"error: {D}/s.toml:4: substrate.poisson: value 0.5 is out of range (expected a number in (-1, 0.5))"}),
      scene("nu_below_minus_one", kSource + "[substrate]\npoisson = -1.2\n",
            {"error: {D}/s.toml:4: substrate.poisson: value -1.2 is out of range (expected a number in (-1, 0.5))"}),
      scene("particle_nu_above_one_half", kSource + "[contact]\nnormal_law = \"hertz\"\nparticle_poisson = 0.6\n",
            {"error: {D}/s.toml:5: contact.particle_poisson: value 0.6 is out of range (expected a number in (-1, 0.5))"}),
      // ---- impossible RSA packing -------------------------------------------------------------
      scene("rsa_packing_impossible", "[[sources]]\ncount = 100000\ncylinder_radius = 0.1\nz_min = 0.1\nz_max = 0.2\n",
            {"error: {D}/s.toml:1: sources[0].count: requests a volume fraction of",
             "(expected below RSA's jamming limit, ~0.36 here: fewer particles or a larger cylinder)"}),
      // ---- empty or inverted extents, zero resolution ------------------------------------------
      scene("plane_extent_inverted", kSource + "[[output.planes]]\ndepth = 0.1\nx_min = 1.0\nx_max = -1.0\n",
            {"error: {D}/s.toml:3: output.planes[0].x_max: must exceed x_min"}),
      scene("plane_extent_empty", kSource + "[[output.planes]]\ndepth = 0.1\ny_min = 0.5\ny_max = 0.5\n",
            {"error: {D}/s.toml:3: output.planes[0].y_max: must exceed y_min"}),
      scene("volume_depths_inverted", kSource + "[output.volume]\nenabled = true\ndepth_min = 0.4\ndepth_max = 0.1\n",
            {"error: {D}/s.toml:3: output.volume.depth_max: must exceed depth_min"}),
      scene("source_heights_inverted", "[[sources]]\ncount = 10\nz_min = 2.0\nz_max = 1.0\n",
            {"error: {D}/s.toml:1: sources[0].z_max: must not be below z_min (expected z_min <= z_max)"}),
      scene("plane_zero_resolution", kSource + "[[output.planes]]\ndepth = 0.1\nnx = 0\n",
            {"error: {D}/s.toml:5: output.planes[0].nx: value 0 is out of range (expected an integer in [1, 8192])"}),
      scene("volume_zero_resolution", kSource + "[output.volume]\nenabled = true\nnz = 0\n",
            {"error: {D}/s.toml:5: output.volume.nz: value 0 is out of range (expected an integer in [1, 4096])"}),
      scene("line_of_one_point", kSource + "[[output.lines]]\nn = 1\n",
            {"error: {D}/s.toml:4: output.lines[0].n: value 1 is out of range (expected an integer in [2, 1000000])"}),
      scene("plane_at_the_surface_with_the_point_kernel", kSource + "[[output.planes]]\ndepth = 0.0\n",
            {"error: {D}/s.toml:4: output.planes[0].depth: depth 0 (the surface) needs output.kernel = \"patch\""}),
      // ---- missing and unreadable paths ----------------------------------------------------------
      {"scene_missing", "run {D}/nope.toml -q -o {D}/out", {}, {"error: {D}/nope.toml:0: (file): cannot open the scene file"}, "{D}/out"},
      {"scene_is_a_folder", "run {D} -q -o {D}/out", {}, {"error: {D}:0: (file): cannot read the scene file"}, "{D}/out"},
      {"validate_missing_scene", "validate {D}/nope.toml", {}, {"error: {D}/nope.toml:0: (file): cannot open the scene file"}, "{D}/nope.toml"},
      // ---- unwritable outputs --------------------------------------------------------------------
      scene("run_output_cannot_be_created", kSource, {"error: /proc/depostress_catalogue/out:0: -o: cannot create the output folder"},
            "", "/proc/depostress_catalogue/out"),
      {"run_output_is_a_file", "run {D}/s.toml -q -o {D}/taken", {{"s.toml", kSource}, {"taken", "x"}},
       {"error: {D}/taken:0: -o: exists and is not a folder (expected an output folder)"}, "{D}/taken/run.h5"},
      csv("stress_output_folder_missing", kLoads, kPoints,
          {"error: {D}/none/out.csv:0: -o: its folder {D}/none does not exist (expected an existing folder)"}, "",
          "{D}/none/out.csv"),
      // The output named is an existing folder (which stays): nothing else to look for.
      csv("stress_output_is_a_folder", kLoads, kPoints, {"error: {D}:0: -o: is a folder (expected an output file)"}, "", "{D}"),
      // As root, access(2) calls /proc writable (CAP_DAC_OVERRIDE) and the open itself fails.
      csv("stress_output_unwritable", kLoads, kPoints,
          {"error: /proc/depostress_catalogue.csv:0: -o: the folder is not writable (expected a folder you may write to)||"
           "error: /proc/depostress_catalogue.csv:0: -o: cannot create the output file"},
          "", "/proc/depostress_catalogue.csv"),
      // ---- loads and points CSV -------------------------------------------------------------------
      csv("loads_column_missing", "x,y,fx,fz\n0,0,0,1\n", kPoints, {"error: {D}/loads.csv:1: fy: missing required column"}),
      csv("loads_column_unknown", "x,y,fx,fy,fz,w\n0,0,0,0,1,2\n", kPoints, {"error: {D}/loads.csv:1: w: unknown column"}),
      csv("loads_column_twice", "x,y,fx,fy,fz,fz\n0,0,0,0,1,2\n", kPoints, {"error: {D}/loads.csv:1: fz: column named twice"}),
      csv("loads_row_with_an_extra_cell", "x,y,fx,fy,fz\n0,0,0,0,1,7\n", kPoints,
          {"error: {D}/loads.csv:2: (row): has 6 cells (expected 5)"}),
      csv("loads_row_with_a_cell_missing", "x,y,fx,fy,fz\n0,0,0,1\n", kPoints,
          {"error: {D}/loads.csv:2: (row): has 4 cells (expected 5)"}),
      csv("loads_nan", "x,y,fx,fy,fz\n0,0,0,0,nan\n", kPoints, {"error: {D}/loads.csv:2: fz: \"nan\" is not a finite number"}),
      csv("loads_inf", "x,y,fx,fy,fz\n0,0,-inf,0,1\n", kPoints, {"error: {D}/loads.csv:2: fx: \"-inf\" is not a finite number"}),
      csv("loads_text_in_a_number", "x,y,fx,fy,fz\n0,0,0,0,ten\n", kPoints,
          {"error: {D}/loads.csv:2: fz: \"ten\" is not a finite number"}),
      csv("loads_number_with_a_unit", "x,y,fx,fy,fz\n0,0,0,0,10N\n", kPoints,
          {"error: {D}/loads.csv:2: fz: \"10N\" is not a finite number"}),
      csv("loads_empty_file", "", kPoints, {"error: {D}/loads.csv:0: (header): missing header line (expected the columns x,y,fx,fy,fz)"}),
      csv("loads_patch_kernel_without_a", kLoads, kPoints,
          {"error: {D}/loads.csv:1: a: missing column (expected the contact radius a for --kernel patch)"}, " --kernel patch"),
      csv("loads_negative_contact_radius", "x,y,fx,fy,fz,a\n0,0,0,0,1,-0.01\n", kPoints,
          {"error: {D}/loads.csv:2: a: must be >= 0 (expected a contact radius)"}, " --kernel patch"),
      csv("points_column_missing", kLoads, "x,y\n0,0\n", {"error: {D}/points.csv:1: z: missing required column"}),
      csv("points_empty_cell", kLoads, "x,y,z\n0,,0.1\n", {"error: {D}/points.csv:2: y: \"\" is not a finite number"}),
      csv("points_empty_file", kLoads, "", {"error: {D}/points.csv:0: (header): missing header line (expected the columns x,y,z)"}),
      csv("points_above_the_surface", kLoads, "x,y,z\n0,0,-0.1\n", {"error: {D}/points.csv:2: z: depth must be > 0"}),
      csv("stress_nu_out_of_range", kLoads, kPoints,
          {"error: --nu:0: nu: value 0.500000 is out of range (expected (-1, 0.5))"}, " --nu 0.5"),
      {"loads_missing", "stress --loads {D}/nope.csv --points {D}/points.csv -o {D}/out.csv", {{"points.csv", kPoints}},
       {"error: {D}/nope.csv:0: (file): cannot open the CSV file"}, "{D}/out.csv"},
      {"loads_is_a_folder", "stress --loads {D} --points {D}/points.csv -o {D}/out.csv", {{"points.csv", kPoints}},
       {"error: {D}:0: (file): cannot read the CSV file"}, "{D}/out.csv"},
      // ---- truncated or foreign HDF5 to stress --from ----------------------------------------------
      {"h5_truncated", "stress --from {D}/run.h5 -o {D}/out.h5", {},
       {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out.h5",
       [](const fs::path& d) { truncated_golden(d / "run.h5", 200000); }},
      {"h5_truncated_in_the_superblock", "stress --from {D}/run.h5 -o {D}/out.h5", {},
       {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out.h5",
       [](const fs::path& d) { truncated_golden(d / "run.h5", 40); }},
      {"h5_is_a_text_file", "stress --from {D}/run.h5 -o {D}/out.h5", {{"run.h5", "x,y,z\n0,0,1\n"}},
       {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out.h5"},
      {"h5_empty_file", "stress --from {D}/run.h5 -o {D}/out.h5", {{"run.h5", ""}},
       {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out.h5"},
      {"h5_missing", "stress --from {D}/run.h5 -o {D}/out.h5", {}, {"--from: File does not exist: {D}/run.h5"}, "{D}/out.h5"},
      {"h5_foreign", "stress --from {D}/run.h5 -o {D}/out.h5", {},
       {"error: {D}/run.h5:0: (input): not a depostress run file (no /scene or /frames)"}, "{D}/out.h5",
       [](const fs::path& d) {
         h5::Handle f = h5::create_file((d / "run.h5").string());
         h5::write_doubles(f.id(), "data", {1.0, 2.0}, 2, 1, "1");
       }},
      from("h5_scene_not_text", RunFile{.scene_as_text = false},
           {"error: {D}/run.h5:0: scene: not a text dataset (expected the scene TOML as a string)"}),
      from("h5_stored_scene_invalid", RunFile{.scene = "[[sources]]\ncount = 0\n"},
           {"error: {D}/run.h5:/scene:2: sources[0].count: value 0 is out of range"}),
      from("h5_frame_without_contact_loads", RunFile{.loads = false},
           {"error: {D}/run.h5:0: frames/000000/contact_loads/particle_id: missing"}),
      from("h5_frame_without_time", RunFile{.time = false}, {"error: {D}/run.h5:0: frames/000000: time: missing"}),
      from("h5_frame_name_not_a_number", RunFile{.frame = "last"},
           {"error: {D}/run.h5:0: frames/last: not a frame number (expected the frame's number in six digits, e.g. frames/000042)"}),
      from("h5_loads_of_unequal_length", RunFile{.position_rows = 1},
           {"error: {D}/run.h5:0: frames/000000/contact_loads/position: holds 2 values (expected 4 for 2 loads)"}),
      {"h5_set_unknown_key", "stress --from {G}/small_run.h5 --set output.planes[0].dpth=0.1 -o {D}/out.h5", {},
       {"error: --set:1: output.planes[0].dpth: unknown key (did you mean \"depth\"?)"}, "{D}/out.h5"},
      {"h5_sets_unknown_name", "stress --from {G}/small_run.h5 --sets top,bottom -o {D}/out.h5", {},
       {"error: --sets:0: bottom: no such evaluation set in {G}/small_run.h5 (expected one of: top, axis)"}, "{D}/out.h5"},
      // ---- a sweep naming an unknown key ---------------------------------------------------------------
      {"sweep_unknown_key", "sweep {D}/sweep.toml -o {D}/out --no-plot",
       {{"scene.toml", kSweepScene},
        {"sweep.toml", "scene = \"scene.toml\"\n[[parameter]]\nkey = \"integrator.phii\"\nvalues = [0.5, 1.0]\n"}},
       {"error: {D}/sweep.toml: point 0 (integrator.phii = 0.5) makes a bad scene:",
        "error: --set:1: integrator.phii: unknown key (did you mean \"phi\"?)"},
       "{D}/out", {}, false, true},
      {"sweep_scene_missing", "sweep {D}/sweep.toml -o {D}/out --no-plot",
       {{"sweep.toml", "scene = \"nope.toml\"\n[[parameter]]\nkey = \"integrator.phi\"\nvalues = [0.5]\n"}},
       {"error: {D}/sweep.toml:1: scene: cannot open '{D}/nope.toml'"}, "{D}/out", {}, false, true},
      {"sweep_key_misspelt", "sweep {D}/sweep.toml -o {D}/out --no-plot",
       {{"scene.toml", kSweepScene},
        {"sweep.toml", "scene = \"scene.toml\"\n[[parameter]]\nkey = \"integrator.phi\"\nvalue = [0.5]\n"}},
       {"error: {D}/sweep.toml:4: parameter[0].value: unknown key (did you mean 'values'?)"}, "{D}/out", {}, false, true},
      // ---- a scene the machine's memory cannot hold; a folder another run is writing (issue 25) -----
      scene("scene_cannot_fit_in_memory", kSource + "[output.volume]\nenabled = true\nnx = 4096\nny = 4096\nnz = 4096\n",
            {"error: {D}/s.toml:0: (memory): the run needs about ", "available (MemAvailable, /proc/meminfo)"}),
      {"run_folder_in_use_by_another_run", "run {D}/s.toml -q -o {D}/out --overwrite", {{"s.toml", kSource}},
       {"error: {D}/out:0: -o: another depostress run (pid " + std::to_string(::getpid()) + ") is writing this folder"},
       "{D}/out/run.h5", [](const fs::path& d) { hold_run_lock(d / "out"); }},
      // ---- layered substrates (issue 22): scenes and stress --substrate-file -----------------------
      scene("layered_without_layers", kSource + "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n",
            {"error: {D}/s.toml:3: substrate.layers: model = \"layered\" needs at least one [[substrate.layers]] table"}),
      scene("layered_thickness_zero",
            kSource + "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.0\nyoungs = 1e9\n",
            {"error: {D}/s.toml:7: substrate.layers[0].thickness: value 0 is out of range (expected a number in (0, inf))"}),
      scene("layered_modulus_negative",
            kSource + "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.1\nyoungs = -1e9\n",
            {"error: {D}/s.toml:8: substrate.layers[0].youngs: value -1e+09 is out of range (expected a number in (0, inf))"}),
      scene("layered_poisson_half",
            kSource + "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\n"
                      "poisson = 0.5\n",
            {"error: {D}/s.toml:9: substrate.layers[0].poisson: value 0.5 is out of range (expected a number in (-1, 0.5))"}),
      scene("layered_point_below_rigid_base",
            kSource + "[substrate]\nmodel = \"layered\"\nbase = \"bonded\"\n[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\n"
                      "[[output.probes]]\nname = \"p\"\npoints = [[0.0, 0.0, 0.2]]\n",
            {"output.probes[0].points: lies below the rigid base"}),
      scene("layered_frictionless_with_tangential_loads",
            kSource + "[substrate]\nmodel = \"layered\"\nbase_youngs = 1e9\n[[substrate.layers]]\nthickness = 0.1\nyoungs = 1e9\n"
                      "interface = \"frictionless\"\n[output]\nload_components = \"all\"\n",
            {"substrate.layers: the frictionless interface under layer 1 carries no shear", "would make them slide"}),
      {"stress_substrate_file_net_tangential_on_frictionless",
       "stress --loads {D}/loads.csv --points {D}/points.csv --substrate-file {D}/s.toml -o {D}/out.csv",
       {{"loads.csv", kLoads}, {"points.csv", kPoints},
        {"s.toml", "[substrate]\nmodel = \"layered\"\nbase_youngs = 1e9\n[[substrate.layers]]\nthickness = 0.05\n"
                   "youngs = 1e10\ninterface = \"frictionless\"\n"}},
       {"error: {D}/loads.csv:0: fx, fy: tangential loads", "would slide"}, "{D}/out.csv"},
      {"stress_substrate_file_unknown_key",
       "stress --loads {D}/loads.csv --points {D}/points.csv --substrate-file {D}/s.toml -o {D}/out.csv",
       {{"loads.csv", kLoads}, {"points.csv", kPoints}, {"s.toml", "[substrate]\nmodel = \"layered\"\nlayres = 1\n"}},
       {"error: {D}/s.toml:", "substrate.layres: unknown key"}, "{D}/out.csv"},
      {"stress_substrate_file_other_table",
       "stress --loads {D}/loads.csv --points {D}/points.csv --substrate-file {D}/s.toml -o {D}/out.csv",
       {{"loads.csv", kLoads}, {"points.csv", kPoints}, {"s.toml", "[simulation]\nduration = 1.0\n"}},
       {"error: {D}/s.toml:", "substrate: missing required section"}, "{D}/out.csv"},
  };
#ifdef DEPOSTRESS_FEM_EXE
  // ---- depostress-fem (built with deal.II only) ------------------------------------------------------
  c.push_back({"fem_compare_truncated_h5", "compare {D}/run.h5 -o {D}/out", {},
               {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out",
               [](const fs::path& d) { truncated_golden(d / "run.h5", 200000); }, true, true});
  c.push_back({"fem_compare_foreign_file", "compare {D}/run.h5 -o {D}/out", {{"run.h5", "not hdf5\n"}},
               {"error: {D}/run.h5:0: (input): cannot open as an HDF5 file"}, "{D}/out", {}, true, true});
  c.push_back({"fem_mesh_missing", "single-patch --mesh {D}/nope.msh -o {D}/out.csv", {},
               {"error: (command line): --mesh: File does not exist: {D}/nope.msh"}, "{D}/out.csv", {}, true, true});
  c.push_back({"fem_mesh_malformed", "single-patch --mesh {D}/block.msh -o {D}/out.csv", {{"block.msh", "$MeshFormat\ngarbage\n"}},
               {"error: {D}/block.msh:0: (mesh): not a readable gmsh hexahedral mesh"}, "{D}/out.csv", {}, true, true});
#endif
  return c;
}

class BadInputCatalogue : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputCatalogue, ExitsWithTwoNamesTheProblemAndLeavesNothing) {
  const BadInput& c = GetParam();
  const fs::path dir = depostress::testing::scratch_dir() / ("depostress_catalogue_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, text] : c.files) std::ofstream(dir / name, std::ios::binary) << text;
  if (c.setup) c.setup(dir);
#ifdef DEPOSTRESS_FEM_EXE
  const std::string exe = c.fem ? DEPOSTRESS_FEM_EXE : DEPOSTRESS_EXE;
#else
  const std::string exe = DEPOSTRESS_EXE;
#endif
  // A process that initializes MPI keeps allocations of OpenMPI's dlopen'ed components to its end,
  // which LeakSanitizer reports with stacks it cannot attribute (tests/CMakeLists.txt, test_sweep):
  // under the sanitizers those rows keep ASan's memory-error checks and drop the leak check.
  const std::string env = c.mpi ? "ASAN_OPTIONS=detect_leaks=0 " : "";
  std::string out;
  const int code = depostress::testing::run_command(env + exe + " " + expand(c.command, dir), &out);
  EXPECT_EQ(code, 2) << out;
  for (const std::string& m : c.message) {
    const std::string want = expand(m, dir);
    const std::size_t bar = want.find("||");
    const bool found = bar == std::string::npos ? out.find(want) != std::string::npos
                                                : out.find(want.substr(0, bar)) != std::string::npos ||
                                                      out.find(want.substr(bar + 2)) != std::string::npos;
    EXPECT_TRUE(found) << "expected: " << want << "\ngot: " << out;
  }
  EXPECT_EQ(out.find("internal"), std::string::npos) << out;
  if (c.must_not_exist != "{D}") {
    EXPECT_FALSE(fs::exists(expand(c.must_not_exist, dir))) << "left behind: " << expand(c.must_not_exist, dir);
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputCatalogue, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<BadInput>& i) { return i.param.name; });

TEST(BadInputCatalogue, HasAtLeastFortyRows) { EXPECT_GE(catalogue().size(), 40u); }

// The hand-made run file the h5_* rows break one piece at a time is accepted whole, so each of
// those rows fails for its own defect.
TEST(BadInputCatalogue, TheHandMadeRunFileIsAcceptedWhole) {
  const fs::path dir = depostress::testing::scratch_dir() / ("depostress_catalogue_" + std::to_string(::getpid()) + "_intact");
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_run(dir / "run.h5", RunFile{});
  std::string out;
  EXPECT_EQ(depostress::testing::run_command(std::string(DEPOSTRESS_EXE) + " stress --from " + (dir / "run.h5").string() +
                                                 " -o " + (dir / "out.h5").string(), &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "out.h5"));
  fs::remove_all(dir);
}

}  // namespace
