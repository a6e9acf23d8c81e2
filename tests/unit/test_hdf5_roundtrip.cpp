// run.h5 writer: write a frame and read every dataset back.
#include "io/hdf5_file.h"
#include "io/run_writer.h"
#include "temp_dir.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace ds = depostress;
namespace h5 = depostress::h5;

TEST(Hdf5, PrimitivesRoundTrip) {
  const std::string path = (depostress::testing::scratch_dir() / "depostress_prims.h5").string();
  {
    h5::Handle f = h5::create_file(path);
    h5::write_doubles(f.id(), "m", {1, 2, 3, 4, 5, 6}, 2, 3, "Pa");
    h5::write_int64(f.id(), "ids", {7, -8, 9});
    h5::write_string(f.id(), "text", "a = 1\nb = \"x\"\n");
    h5::Handle g = h5::create_group(f.id(), "g");
    h5::set_attribute(g.id(), "time", 0.125);
  }
  h5::Handle f = h5::open_file(path);
  std::size_t rows = 0, cols = 0;
  EXPECT_EQ(h5::read_doubles(f.id(), "m", &rows, &cols), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(cols, 3u);
  EXPECT_EQ(h5::read_int64(f.id(), "ids"), (std::vector<std::int64_t>{7, -8, 9}));
  EXPECT_EQ(h5::read_string(f.id(), "text"), "a = 1\nb = \"x\"\n");
  h5::Handle dset(H5Dopen2(f.id(), "m", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(h5::read_attribute_string(dset.id(), "units"), "Pa");
  h5::Handle g = h5::open_group(f.id(), "g");
  EXPECT_EQ(h5::read_attribute_double(g.id(), "time"), 0.125);
  std::filesystem::remove(path);
}

TEST(RunWriter, FrameRoundTrip) {
  const std::string path = (depostress::testing::scratch_dir() / "depostress_frame.h5").string();
  ds::ParticleSet p;
  ds::ParticleProperties props;
  p.add(ds::Vec3(0.1, 0.2, 0.3), ds::Vec3(1, 2, 3), props);
  p.add(ds::Vec3(-0.1, 0.0, 0.05), ds::Vec3(0, 0, -1), props);
  ds::ContactLoads loads(1);
  loads[0].particle_id = 1, loads[0].position = ds::Vec2(-0.1, 0.0), loads[0].force = ds::Vec3(0.5, -0.25, 10.0);
  loads[0].contact_radius = 0.004;
  ds::EvaluationSet set{"top", ds::SetKind::Plane, {ds::Vec3(0, 0, 0.1), ds::Vec3(0.1, 0, 0.1)}, 2, 1, 0.1};
  ds::FrameStress fs;
  ds::SetStress ss;
  ss.tensor = {ds::Stress{1, 2, 3, 4, 5, 6}, ds::Stress{-1, -2, -3, -4, -5, -6}};
  ss.derived = ds::derive_fields(ss.tensor);
  fs.sets.push_back(ss);
  fs.volume_metric = 42.0;
  {
    ds::RunWriter w(path, "x = 1\n", "scene.toml", {set}, true);
    w.write_frame(0, 0, 0.5, p, loads, &fs);
    w.write_timeseries(0, {{0.0, 0.0, 0, 0, 1.0, ds::Vec3(0, 0, 10), 1, 0, 2}}, {{0.5, 42.0, {7.0}, 1}});
  }
  h5::Handle f = h5::open_file(path);
  EXPECT_EQ(h5::read_string(f.id(), "scene"), "x = 1\n");
  h5::Handle fr = h5::open_group(f.id(), "frames/000000");
  EXPECT_EQ(h5::read_attribute_double(fr.id(), "time"), 0.5);
  EXPECT_EQ(h5::read_doubles(fr.id(), "particles/position"), (std::vector<double>{0.1, 0.2, 0.3, -0.1, 0.0, 0.05}));
  EXPECT_EQ(h5::read_int64(fr.id(), "particles/id"), (std::vector<std::int64_t>{0, 1}));
  EXPECT_EQ(h5::read_doubles(fr.id(), "contact_loads/force"), (std::vector<double>{0.5, -0.25, 10.0}));
  EXPECT_EQ(h5::read_doubles(fr.id(), "contact_loads/position"), (std::vector<double>{-0.1, 0.0}));
  EXPECT_EQ(h5::read_doubles(fr.id(), "contact_loads/contact_radius"), (std::vector<double>{0.004}));
  std::size_t rows = 0, cols = 0;
  const auto t = h5::read_doubles(fr.id(), "stress/top/tensor", &rows, &cols);
  EXPECT_EQ(rows, 2u);
  EXPECT_EQ(cols, 6u);
  EXPECT_EQ(t[5], 6.0);
  EXPECT_EQ(t[6], -1.0);
  EXPECT_NEAR(h5::read_doubles(fr.id(), "stress/top/dev_norm")[0], ds::deviatoric_norm(ss.tensor[0]), 1e-12);
  EXPECT_EQ(h5::read_doubles(f.id(), "timeseries/volume_metric"), (std::vector<double>{42.0}));
  EXPECT_EQ(h5::read_doubles(f.id(), "timeseries/peak_dev_norm_top"), (std::vector<double>{7.0}));
  EXPECT_EQ(h5::read_doubles(f.id(), "timeseries/substrate_force"), (std::vector<double>{0, 0, 10}));
  EXPECT_EQ(h5::read_doubles(f.id(), "sets/top/display_points")[2], -0.1);
  std::filesystem::remove(path);
}
