// ParaView output of a World3 (run/output_vtk_3d.hpp), parsed back by a small reader of the VTK
// XML arrays: counts, components, every number bit for bit (shortest round-trip decimals), the
// lines of a loaded column (sphere pairs, floor and piston to the contact point) and of pairs
// necked across the x and z seams (drawn to b's nearest image, length 2r); and, where
// python3-vtk is installed, the files read by VTK's own vtkXMLPolyDataReader without complaint.
#include "output_vtk_3d.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace compacta {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The attribute `key` of the XML start tag that begins at `tag`.
std::string attribute(const std::string& xml, std::size_t tag, const std::string& key) {
  const std::size_t end = xml.find('>', tag);
  const std::size_t at = xml.find(" " + key + "=\"", tag);
  if (at == std::string::npos || at > end) return "";
  const std::size_t from = at + key.size() + 3;
  return xml.substr(from, xml.find('"', from) - from);
}

struct Array {
  int components = 0;
  std::size_t tuples = 0;
  std::vector<double> values;
};

// The DataArray named `name`, or the unnamed one of <Points> for name "Points".
Array data_array(const std::string& xml, const std::string& name) {
  std::size_t tag = name == "Points" ? xml.find("<DataArray", xml.find("<Points>"))
                                     : xml.find("<DataArray type=\"", 0);
  if (name != "Points") {
    while (tag != std::string::npos && attribute(xml, tag, "Name") != name) {
      tag = xml.find("<DataArray", tag + 1);
    }
  }
  Array a;
  if (tag == std::string::npos) return a;
  a.components = std::stoi(attribute(xml, tag, "NumberOfComponents"));
  a.tuples = std::stoul(attribute(xml, tag, "NumberOfTuples"));
  const std::size_t begin = xml.find('>', tag) + 1;
  const std::string body = xml.substr(begin, xml.find("</DataArray>", begin) - begin);
  const char* p = body.c_str();
  char* end = nullptr;
  for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
    a.values.push_back(v);
    p = end;
  }
  return a;
}

class OutputVtk3 : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("compacta_vtk3_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

WorldSettings periodic(double side) {
  WorldSettings ws;
  ws.periodic_x = true;
  ws.period_x = side;
  ws.time_step = 1e-2;
  ws.solver.tolerance = 1e-10;
  ws.solver.max_sweeps = 100000;
  return ws;
}

double at(Vec3 v, int c) {
  return c == 0 ? v.x : c == 1 ? v.y : v.z;
}

TEST_F(OutputVtk3, ColumnUnderThePistonReadsBackBitForBit) {
  // Three spheres on the floor under the piston, gravity on: two pair lines, one to the floor,
  // one to the piston, all closed under compression.
  WorldSettings ws = periodic(5.0);
  ws.gravity = {0.0, -1.0};
  World3 world(ws, 5.0);
  const BodyId floor = world.add_plane({});
  const BodyId piston = world.add_piston({.y = 6.0, .force = 2.0, .feels_gravity = false});
  std::vector<BodyId> spheres;
  for (int i = 0; i < 3; ++i) {
    spheres.push_back(world.add_sphere(
        {.position = {2.5, 2.0 * i + 1.0, 2.5}, .angular_velocity = {0.1 * i, 0.0, -0.3}}));
  }
  for (int s = 0; s < 3; ++s) world.step();

  write_particles_vtp(world, file("p.vtp"));
  write_contacts_vtp(world, file("c.vtp"));
  EXPECT_FALSE(fs::exists(file("p.vtp.tmp")));
  const std::string p = read_text(file("p.vtp"));
  EXPECT_NE(p.find("NumberOfPoints=\"3\" NumberOfVerts=\"3\""), std::string::npos);
  EXPECT_EQ(data_array(p, "TimeValue").values, std::vector<double>{world.time()});
  const Array points = data_array(p, "Points");
  const Array radius = data_array(p, "radius");
  const Array velocity = data_array(p, "velocity");
  const Array omega = data_array(p, "angular_velocity");
  ASSERT_EQ(points.values.size(), 9u);
  ASSERT_EQ(velocity.components, 3);
  ASSERT_EQ(omega.values.size(), 9u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(radius.values[k], 1.0);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(points.values[3 * k + c], at(world.position(spheres[k]), c));
      EXPECT_EQ(velocity.values[3 * k + c], at(world.velocity(spheres[k]), c));
      EXPECT_EQ(omega.values[3 * k + c], at(world.angular_velocity(spheres[k]), c));
    }
  }
  EXPECT_EQ(data_array(p, "contact_count").values, (std::vector<double>{1, 2, 1}));
  EXPECT_EQ(data_array(p, "wall_contact_count").values, (std::vector<double>{1, 0, 1}));
  EXPECT_EQ(data_array(p, "id").values,
            (std::vector<double>{static_cast<double>(spheres[0].index),
                                 static_cast<double>(spheres[1].index),
                                 static_cast<double>(spheres[2].index)}));

  const std::string c = read_text(file("c.vtp"));
  const std::vector<ContactView3> views = world.contacts();
  ASSERT_EQ(views.size(), 4u);
  EXPECT_NE(c.find("NumberOfPoints=\"8\" NumberOfVerts=\"0\" NumberOfLines=\"4\""),
            std::string::npos);
  const Array force_n = data_array(c, "force_n");
  const Array force_t = data_array(c, "force_t");
  const Array torque_r = data_array(c, "torque_r");
  const Array kind = data_array(c, "kind");
  const Array body_b = data_array(c, "body_b");
  const Array ends = data_array(c, "Points");
  ASSERT_EQ(force_n.values.size(), 4u);
  ASSERT_EQ(force_t.values.size(), 12u);
  ASSERT_EQ(torque_r.components, 3);
  ASSERT_EQ(data_array(c, "torque_o").values.size(), 4u);
  ASSERT_EQ(ends.values.size(), 24u);
  EXPECT_EQ(data_array(c, "connectivity").values.size(), 8u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(force_n.values[k], views[k].force_n);
    EXPECT_GT(force_n.values[k], 0.0);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(force_t.values[3 * k + d], at(views[k].force_t, d));
    const auto a = views[k].a;
    const double expected_kind = a == floor ? 1.0 : a == piston ? 2.0 : 0.0;
    EXPECT_EQ(kind.values[k], expected_kind);
    EXPECT_EQ(body_b.values[k], static_cast<double>(views[k].b.index));
    if (expected_kind != 0.0) {  // to the contact point on the plane: y = 0 or 6 (mid-gap)
      EXPECT_NEAR(ends.values[6 * k + 4], a == floor ? 0.0 : 6.0, 1e-9);
      EXPECT_EQ(ends.values[6 * k + 1], world.position(views[k].b).y);
    }
  }
}

TEST_F(OutputVtk3, PairsAcrossTheSeamsRunToTheNearestImage) {
  // A pair touching across x = 0 and one across z = 0, necked (World3::form_necks): each line
  // runs from the centre of a, 2r long, to b's image outside the box.
  const double side = 10.0;
  WorldSettings ws = periodic(side);
  ws.particle_material.cohesion_force = 1.0;
  World3 world(ws, side);
  world.add_plane({});
  world.add_piston({.y = 20.0});
  world.add_sphere({.position = {0.5, 5.0, 5.0}});
  world.add_sphere({.position = {side - 1.5, 5.0, 5.0}});
  world.add_sphere({.position = {5.0, 5.0, 0.25}});
  world.add_sphere({.position = {5.0, 5.0, side - 1.75}});
  ASSERT_EQ(world.form_necks(1e-9), 2u);
  write_contacts_vtp(world, file("c.vtp"));
  const std::string c = read_text(file("c.vtp"));
  const Array ends = data_array(c, "Points");
  const Array neck = data_array(c, "neck");
  ASSERT_EQ(ends.values.size(), 12u);
  EXPECT_EQ(neck.values, (std::vector<double>{1, 1}));
  for (std::size_t k = 0; k < 2; ++k) {
    const double* from = &ends.values[6 * k];
    const double* to = from + 3;
    const double dx = to[0] - from[0], dy = to[1] - from[1], dz = to[2] - from[2];
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), 2.0, 1e-12);
    const bool outside = to[0] < 0.0 || to[0] >= side || to[2] < 0.0 || to[2] >= side;
    const bool from_outside = from[0] < 0.0 || from[0] >= side || from[2] < 0.0 || from[2] >= side;
    EXPECT_TRUE(outside);
    EXPECT_FALSE(from_outside);
  }
}

// VTK's reader on both files: its messages (none expected) and a summary line per file.
constexpr const char* kVtkReader = R"PY(
import sys
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
messages = vtkStringOutputWindow()
vtkOutputWindow.SetInstance(messages)
for path in sys.argv[1:]:
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    arrays = [pd.GetPointData().GetArray(i) for i in range(pd.GetPointData().GetNumberOfArrays())]
    arrays += [pd.GetCellData().GetArray(i) for i in range(pd.GetCellData().GetNumberOfArrays())]
    print(pd.GetNumberOfPoints(), pd.GetNumberOfVerts(), pd.GetNumberOfLines(),
          " ".join("%s:%d" % (a.GetName(), a.GetNumberOfComponents()) for a in arrays))
print("messages:" + messages.GetOutput().replace("\n", " "))
)PY";

TEST_F(OutputVtk3, VtkReadsBothFiles) {
  const std::string probe =
      std::string(COMPACTA_PYTHON) + " -c 'import vtkmodules.vtkIOXML' >/dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) GTEST_SKIP() << COMPACTA_PYTHON << " cannot import vtk";
  WorldSettings ws = periodic(5.0);
  ws.gravity = {0.0, -1.0};
  World3 world(ws, 5.0);
  world.add_plane({});
  world.add_piston({.y = 4.0, .force = 1.0, .feels_gravity = false});
  world.add_sphere({.position = {2.5, 1.0, 2.5}});
  world.add_sphere({.position = {2.5, 3.0, 2.5}});
  world.step();
  write_particles_vtp(world, file("p.vtp"));
  write_contacts_vtp(world, file("c.vtp"));
  std::ofstream(file("read.py")) << kVtkReader;
  const std::string cmd = std::string(COMPACTA_PYTHON) + " " + file("read.py") + " " +
                          file("p.vtp") + " " + file("c.vtp");
  std::string text;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[4096];
  std::size_t got;
  while ((got = fread(buf, 1, sizeof(buf), pipe)) > 0) text.append(buf, got);
  EXPECT_EQ(pclose(pipe), 0) << text;
  EXPECT_EQ(text,
            "2 2 0 radius:1 velocity:3 angular_velocity:3 contact_count:1 wall_contact_count:1 "
            "id:1\n"
            "6 0 3 force_n:1 force_t:3 torque_r:3 torque_o:1 gap:1 neck:1 state:1 kind:1 "
            "body_a:1 body_b:1\n"
            "messages:\n");
}

}  // namespace
}  // namespace compacta
