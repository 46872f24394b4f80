// ParaView output (run/output_vtk.hpp) read back by VTK's own XML reader (python3-vtk9), not by
// a parser of ours: what ParaView shows must be the World's state to the last bit. Particle
// positions, radii, velocities and counts, contact endpoints and forces of a small cohesive
// deposit in a periodic box, with pairs across the seam; and the .pvd collection parsed as XML
// with every referenced file read by vtkXMLPolyDataReader.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "output_vtk.hpp"
#include "world.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPeriod = 10.0;

// Reads every .vtp or .pvd given on the command line with VTK and prints one JSON object keyed
// by argument. VTK's error and warning messages are captured and reported, so a file that VTK
// reads only with complaints fails the test.
constexpr const char* kReader = R"PY(
import json, os, sys
import xml.etree.ElementTree as ET
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

messages = vtkStringOutputWindow()
vtkOutputWindow.SetInstance(messages)

def arrays(data):
    out = {}
    for i in range(data.GetNumberOfArrays()):
        a = data.GetArray(i)
        out[a.GetName()] = {
            "type": a.GetDataTypeAsString(),
            "components": a.GetNumberOfComponents(),
            "values": [list(a.GetTuple(k)) for k in range(a.GetNumberOfTuples())],
        }
    return out

def read_vtp(path):
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    cells = []
    for i in range(pd.GetNumberOfCells()):
        c = pd.GetCell(i)
        cells.append([c.GetCellType()] + [c.GetPointId(j) for j in range(c.GetNumberOfPoints())])
    return {
        "points": [list(pd.GetPoint(i)) for i in range(pd.GetNumberOfPoints())],
        "verts": pd.GetNumberOfVerts(),
        "lines": pd.GetNumberOfLines(),
        "cells": cells,
        "point_data": arrays(pd.GetPointData()),
        "cell_data": arrays(pd.GetCellData()),
        "field_data": arrays(pd.GetFieldData()),
    }

def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    steps = []
    for ds in root.find("Collection").findall("DataSet"):
        f = os.path.join(os.path.dirname(path), ds.get("file"))
        steps.append({"time": float(ds.get("timestep")), "file": ds.get("file"),
                      "data": read_vtp(f)})
    return {"steps": steps}

out = {}
for p in sys.argv[1:]:
    out[p] = read_pvd(p) if p.endswith(".pvd") else read_vtp(p)
out["vtk_messages"] = messages.GetOutput()
print(json.dumps(out))
)PY";

bool python_has_vtk() {
  const std::string cmd =
      std::string(COMPACTA_PYTHON) + " -c 'import vtkmodules.vtkIOXML' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// A fresh directory per test, removed afterwards.
class OutputVtk : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!python_has_vtk()) GTEST_SKIP() << COMPACTA_PYTHON << " cannot import vtk";
    dir_ = fs::temp_directory_path() /
           ("compacta_vtk_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Runs the VTK reader on the given files; fails the test on VTK messages.
  json read_with_vtk(const std::vector<std::string>& files) const {
    const std::string script = file("read_back.py");
    std::ofstream(script) << kReader;
    std::string cmd = std::string(COMPACTA_PYTHON) + " " + script;
    for (const auto& f : files) cmd += " '" + f + "'";
    std::string text;
    FILE* pipe = popen(cmd.c_str(), "r");
    EXPECT_NE(pipe, nullptr);
    if (pipe == nullptr) return {};
    char buf[4096];
    std::size_t got;
    while ((got = fread(buf, 1, sizeof(buf), pipe)) > 0) text.append(buf, got);
    EXPECT_EQ(pclose(pipe), 0) << text;
    json j = json::parse(text);
    EXPECT_EQ(j.at("vtk_messages").get<std::string>(), "");
    return j;
  }

  fs::path dir_;
};

// Five touching disks on a frictional floor, a row closed across the seam (x = 9 touches x = 1
// through x = 0), a disk sitting on the seam in the groove of that pair, and a smaller disk
// dropped into the groove between x = 3 and x = 5 from a gap of 0.02 (it lands at t ≈ 0.2), and
// one falling onto x = 7 from a gap of 0.08 (still open at t = 0.3). Cohesive, with necks
// given to the touching pairs at t = 0.
World make_deposit(std::vector<BodyId>& disks) {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.gravity = {0.0, -1.0};
  ws.periodic_x = true;
  ws.period_x = kPeriod;
  ws.particle_material = {
      .friction = 0.5, .rolling_friction = 0.1, .cohesion_force = 0.5, .cohesion_range = 1e-2};
  ws.solver.tolerance = 1e-10;
  ws.solver.max_sweeps = 10000;
  World w(ws);
  w.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = {.friction = 0.4}});
  for (const double x : {1.0, 3.0, 5.0, 7.0, 9.0}) {
    disks.push_back(w.add_disk({.position = {x, 1.0}}));
  }
  disks.push_back(w.add_disk({.position = {0.0, 1.0 + std::sqrt(3.0)}}));
  disks.push_back(w.add_disk({.position = {7.0, 3.08}}));  // still falling: an open candidate
  const double groove = 1.0 + std::sqrt(1.6 * 1.6 - 1.0);
  disks.push_back(w.add_disk({.position = {4.0, groove + 0.02}, .radius = 0.6}));
  w.form_necks(1e-9);
  return w;
}

bool drawn(const ContactView& c) {
  return (c.state & kClosed) || c.neck;
}

double periodic_dx(double x1, double x2) {
  return std::remainder(x1 - x2, kPeriod);
}

// Prediction: vtkXMLPolyDataReader sees one vertex per disk at the disk's centre (z = 0) with
// its radius, velocity (z = 0), spin and body index exactly as the World has them, and a
// contact_count equal to the number of disk–disk pairs that are closed or necked.
TEST_F(OutputVtk, ParticlesReadBackByVtkAreTheWorldsDisks) {
  std::vector<BodyId> disks;
  World w = make_deposit(disks);
  for (int s = 0; s < 30; ++s) w.step();

  std::map<std::uint32_t, int> expected_count, expected_wall_count;
  for (const ContactView& c : w.contacts()) {
    if (!drawn(c)) continue;
    if (w.bodies().is_disk(c.a.index)) {
      ++expected_count[c.a.index];
      ++expected_count[c.b.index];
    } else {
      ++expected_wall_count[c.b.index];
    }
  }
  ASSERT_GT(expected_count[disks.back().index], 0) << "the dropped disk has landed";

  const std::string path = file("particles.vtp");
  write_particles_vtp(w, path);
  const json r = read_with_vtk({path}).at(path);
  ASSERT_EQ(r.at("points").size(), disks.size());
  EXPECT_EQ(r.at("verts").get<int>(), static_cast<int>(disks.size()));
  EXPECT_EQ(r.at("lines").get<int>(), 0);
  EXPECT_EQ(r.at("field_data").at("TimeValue").at("values").at(0).at(0).get<double>(), w.time());
  const json& pd = r.at("point_data");
  EXPECT_EQ(pd.at("radius").at("type"), "double");
  EXPECT_EQ(pd.at("velocity").at("components").get<int>(), 3);
  EXPECT_EQ(pd.at("contact_count").at("type"), "int");
  EXPECT_EQ(pd.at("id").at("type"), "int");
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const BodyId b = disks[k];
    SCOPED_TRACE(k);
    EXPECT_EQ(r.at("cells").at(k), json::array({1, static_cast<int>(k)}));  // VTK_VERTEX of point k
    const json& p = r.at("points").at(k);
    EXPECT_NEAR(p[0].get<double>(), w.position(b).x, 1e-9);
    EXPECT_NEAR(p[1].get<double>(), w.position(b).y, 1e-9);
    EXPECT_EQ(p[2].get<double>(), 0.0);
    EXPECT_EQ(pd.at("radius").at("values").at(k).at(0).get<double>(), w.radius(b));
    EXPECT_EQ(pd.at("angle").at("values").at(k).at(0).get<double>(), w.angle(b));
    EXPECT_EQ(pd.at("velocity").at("values").at(k).at(0).get<double>(), w.velocity(b).x);
    EXPECT_EQ(pd.at("velocity").at("values").at(k).at(1).get<double>(), w.velocity(b).y);
    EXPECT_EQ(pd.at("velocity").at("values").at(k).at(2).get<double>(), 0.0);
    EXPECT_EQ(pd.at("angular_velocity").at("values").at(k).at(0).get<double>(),
              w.angular_velocity(b));
    EXPECT_EQ(pd.at("id").at("values").at(k).at(0).get<int>(), static_cast<int>(b.index));
    EXPECT_EQ(pd.at("contact_count").at("values").at(k).at(0).get<int>(), expected_count[b.index]);
    EXPECT_EQ(pd.at("wall_contact_count").at("values").at(k).at(0).get<int>(),
              expected_wall_count[b.index]);
  }
  // The five floor disks touch the floor; the seam pair (x = 1, 9) and the disk on it close a
  // triangle through the seam: 3 contacts for each of disks 0 and 4 (two neighbours + top).
  EXPECT_EQ(pd.at("contact_count").at("values").at(0).at(0).get<int>(), 3);
  EXPECT_EQ(pd.at("contact_count").at("values").at(4).at(0).get<int>(), 3);
  EXPECT_EQ(pd.at("contact_count").at("values").at(5).at(0).get<int>(), 2);
}

// Prediction: one VTK line per closed or necked contact, in contact order; a disk–disk line runs
// from a's centre to b's image at distance r_a + r_b + h along n (b's centre modulo L_x, never
// across the box), a wall line from the disk centre to the mid-gap point on the floor; the cell
// arrays are the contact's forces, gap, neck and state bits exactly.
TEST_F(OutputVtk, ContactLinesReadBackByVtkAreTheClosedAndNeckedPairs) {
  std::vector<BodyId> disks;
  World w = make_deposit(disks);
  for (int s = 0; s < 30; ++s) w.step();
  std::vector<ContactView> expected;
  int open_candidates = 0;
  for (const ContactView& c : w.contacts()) {
    if (drawn(c)) {
      expected.push_back(c);
    } else {
      ++open_candidates;
    }
  }
  ASSERT_GE(expected.size(), 12u);  // 5 floor + 5 row + 2 seam top + 2 dropped disk
  ASSERT_GT(open_candidates, 0) << "the scene should also test that open pairs are left out";

  const std::string path = file("contacts.vtp");
  write_contacts_vtp(w, path);
  const json r = read_with_vtk({path}).at(path);
  ASSERT_EQ(r.at("lines").get<std::size_t>(), expected.size());
  ASSERT_EQ(r.at("points").size(), 2 * expected.size());
  const json& cd = r.at("cell_data");
  EXPECT_EQ(cd.at("force_n").at("type"), "double");
  EXPECT_EQ(cd.at("neck").at("type"), "int");
  EXPECT_EQ(cd.at("state").at("type"), "int");
  int across_seam = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const ContactView& c = expected[k];
    SCOPED_TRACE(k);
    const json& cell = r.at("cells").at(k);
    ASSERT_EQ(cell[0].get<int>(), 3);  // VTK_LINE
    const json& p0 = r.at("points").at(cell.at(1).get<std::size_t>());
    const json& p1 = r.at("points").at(cell.at(2).get<std::size_t>());
    const Vec2 from{p0[0].get<double>(), p0[1].get<double>()};
    const Vec2 to{p1[0].get<double>(), p1[1].get<double>()};
    EXPECT_EQ(p0[2].get<double>(), 0.0);
    EXPECT_EQ(p1[2].get<double>(), 0.0);
    if (w.bodies().is_disk(c.a.index)) {
      EXPECT_EQ(cd.at("kind").at("values").at(k).at(0).get<int>(), 0);
      EXPECT_NEAR(from.x, w.position(c.a).x, 1e-9);
      EXPECT_NEAR(from.y, w.position(c.a).y, 1e-9);
      const Vec2 image = w.position(c.a) + (w.radius(c.a) + w.radius(c.b) + c.gap) * c.normal;
      EXPECT_NEAR(to.x, image.x, 1e-9);
      EXPECT_NEAR(to.y, image.y, 1e-9);
      EXPECT_NEAR(periodic_dx(to.x, w.position(c.b).x), 0.0, 1e-9);
      EXPECT_NEAR(to.y, w.position(c.b).y, 1e-9);
      EXPECT_LT(std::abs(to.x - from.x), 2.0 * 1.0 + 1e-6) << "no line spans the box";
      if (to.x < 0.0 || to.x >= kPeriod) ++across_seam;
    } else {
      EXPECT_EQ(cd.at("kind").at("values").at(k).at(0).get<int>(), 1);
      EXPECT_NEAR(from.x, w.position(c.b).x, 1e-9);
      EXPECT_NEAR(from.y, w.position(c.b).y, 1e-9);
      EXPECT_NEAR(to.x, w.position(c.b).x, 1e-9);
      EXPECT_NEAR(to.y, 0.5 * c.gap, 1e-9);
    }
    EXPECT_EQ(cd.at("force_n").at("values").at(k).at(0).get<double>(), c.force_n);
    EXPECT_EQ(cd.at("force_t").at("values").at(k).at(0).get<double>(), c.force_t);
    EXPECT_EQ(cd.at("torque_r").at("values").at(k).at(0).get<double>(), c.torque_r);
    EXPECT_EQ(cd.at("gap").at("values").at(k).at(0).get<double>(), c.gap);
    EXPECT_EQ(cd.at("neck").at("values").at(k).at(0).get<int>(), c.neck ? 1 : 0);
    EXPECT_EQ(cd.at("state").at("values").at(k).at(0).get<int>(), c.state);
    EXPECT_EQ(cd.at("body_a").at("values").at(k).at(0).get<int>(), static_cast<int>(c.a.index));
    EXPECT_EQ(cd.at("body_b").at("values").at(k).at(0).get<int>(), static_cast<int>(c.b.index));
  }
  // The row pair (9, 1) and the seam disk's pair with x = 9 or x = 1 close through the seam.
  EXPECT_GE(across_seam, 2);
}

// Prediction: an empty World gives files VTK reads without complaint, with zero points and cells.
TEST_F(OutputVtk, EmptyWorldGivesValidEmptyFiles) {
  World w;
  write_particles_vtp(w, file("p.vtp"));
  write_contacts_vtp(w, file("c.vtp"));
  const json r = read_with_vtk({file("p.vtp"), file("c.vtp")});
  for (const auto& f : {file("p.vtp"), file("c.vtp")}) {
    EXPECT_EQ(r.at(f).at("points").size(), 0u);
    EXPECT_EQ(r.at(f).at("cells").size(), 0u);
  }
}

// Prediction: a series rewritten after every snapshot lists exactly the (time, file) entries
// added so far, in order; every referenced file is readable and holds the state at its time;
// no temporary file is left behind.
TEST_F(OutputVtk, PvdCollectionListsEverySnapshotInTimeOrder) {
  std::vector<BodyId> disks;
  World w = make_deposit(disks);
  PvdSeries particles(dir_.string(), "particles");
  PvdSeries contacts(dir_.string(), "contacts");
  std::vector<double> times;
  std::vector<std::size_t> lines;
  std::vector<double> height;  // y of the dropped disk
  for (int snap = 0; snap < 3; ++snap) {
    for (int s = 0; s < 10; ++s) w.step();
    const std::string p = "particles_" + std::to_string(snap) + ".vtp";
    const std::string c = "contacts_" + std::to_string(snap) + ".vtp";
    write_particles_vtp(w, file(p));
    write_contacts_vtp(w, file(c));
    particles.add(w.time(), p);
    contacts.add(w.time(), c);
    particles.write();
    contacts.write();
    times.push_back(w.time());
    lines.push_back(contact_lines(w).size());
    height.push_back(w.position(disks.back()).y);
  }
  EXPECT_EQ(particles.path(), file("particles.pvd"));
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  const json r = read_with_vtk({particles.path(), contacts.path()});
  const json& ps = r.at(particles.path()).at("steps");
  const json& cs = r.at(contacts.path()).at("steps");
  ASSERT_EQ(ps.size(), 3u);
  ASSERT_EQ(cs.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(ps[k].at("time").get<double>(), times[k]);
    EXPECT_EQ(cs[k].at("time").get<double>(), times[k]);
    EXPECT_EQ(ps[k].at("file"), "particles_" + std::to_string(k) + ".vtp");
    EXPECT_EQ(
        ps[k].at("data").at("field_data").at("TimeValue").at("values").at(0).at(0).get<double>(),
        times[k]);
    EXPECT_EQ(ps[k].at("data").at("points").size(), disks.size());
    EXPECT_NEAR(ps[k].at("data").at("points").at(disks.size() - 1).at(1).get<double>(), height[k],
                1e-9);
    EXPECT_EQ(cs[k].at("data").at("lines").get<std::size_t>(), lines[k]);
  }
}

// Prediction: writing into a directory that does not exist is an error, not a silent no-op.
TEST_F(OutputVtk, WritingWhereNoDirectoryExistsThrows) {
  World w;
  EXPECT_THROW(write_particles_vtp(w, file("missing/p.vtp")), std::runtime_error);
  PvdSeries s(file("missing"), "series");
  s.add(0.0, "p.vtp");
  EXPECT_THROW(s.write(), std::runtime_error);
}

}  // namespace
}  // namespace compacta
