// `flexdyn run` of the linearized analyses as a user meets it: modes.csv and mode_shapes.csv
// exactly as MODEL_FORMAT.md lays them out, the states in nodes.csv, the ParaView files of the
// modes, the summary and the terminal table, and the failures (exit 1 and 2).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "app/cli_helpers.hpp"
#include "verification/verification_helpers.hpp"

namespace flexdyn::verification {
namespace {

namespace fs = std::filesystem;

/// A clamped-free rod of `elements` elements along x; `analysis` is the flow map of the
/// analysis key, `extra` more top-level text (loads).
std::string rod_model(const std::string& analysis, int elements, const std::string& extra = "") {
  return "analysis: " + analysis + R"(
sections:
  - id: rod
    material: {E: 2.1e11, nu: 0.3, rho: 7850}
    shape: {circle: {radius: 0.01}}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
members:
  - {id: m, from: root, to: tip, section: rod, elements: )" +
         std::to_string(elements) + R"(}
supports:
  - {node: root, fix: all}
)" + extra;
}

TEST(ModalCli, ModesShapesStatesAndParaViewFilesOfASpinningRod) {
  const fs::path dir = fresh_directory("modal_cli_spin");
  write_text(dir / "rod.yaml",
             rod_model("{type: modal, modes: 3, spin: {axis: [0, 0, 1], rates: [0, 100]}}", 6));
  const Outcome o = flexdyn("run rod.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("damping_ratio"), std::string::npos) << o.out;  // the table
  const fs::path out = dir / "rod_out";
  const Csv modes = read_csv(out / "modes.csv");
  EXPECT_EQ(modes.header, "rate,mode,frequency,omega,damping_ratio");
  ASSERT_EQ(modes.rows.size(), 6u);  // 3 modes at each of 2 rates
  for (std::size_t i = 0; i < modes.rows.size(); ++i) {
    EXPECT_EQ(modes.value(i, "rate"), i < 3 ? 0.0 : 100.0);
    EXPECT_EQ(modes.value(i, "mode"), static_cast<double>(i % 3 + 1));
    EXPECT_NEAR(modes.value(i, "omega"), 2.0 * M_PI * modes.value(i, "frequency"),
                1e-12 * modes.value(i, "omega"));
    EXPECT_EQ(modes.value(i, "damping_ratio"), 0.0);  // conservative: MODEL_FORMAT.md
  }
  // centrifugal stiffening raises the lowest frequency of the spinning rod
  EXPECT_GT(modes.value(3, "frequency"), modes.value(0, "frequency"));
  const Csv shapes = read_csv(out / "mode_shapes.csv");
  EXPECT_EQ(shapes.header, "rate,mode,node,ux,uy,uz,rx,ry,rz");
  ASSERT_EQ(shapes.rows.size(), 6u * 7u);  // every mode, every node
  for (std::size_t mode = 0; mode < 6; ++mode) {
    double largest = 0.0;
    for (std::size_t k = 0; k < 7; ++k) {
      const std::size_t row = 7 * mode + k;
      for (const char* c : {"ux", "uy", "uz"})
        largest = std::max(largest, std::abs(shapes.value(row, c)));
      if (k == 0) {  // the clamped root does not move
        for (const char* c : {"ux", "uy", "uz", "rx", "ry", "rz"})
          EXPECT_EQ(shapes.value(row, c), 0.0);
      }
    }
    EXPECT_NEAR(largest, 1.0, 1e-12);  // MODEL_FORMAT.md: largest translation 1
  }
  // one state per rate in nodes.csv (time = the rate); the spinning one stretched outward
  const Csv nodes = read_csv(out / "nodes.csv");
  ASSERT_EQ(nodes.rows.size(), 14u);
  EXPECT_EQ(nodes.value(0, "time"), 0.0);
  EXPECT_EQ(nodes.value(7, "time"), 100.0);
  EXPECT_GT(nodes.value(13, "ux"), 0.0);
  // ParaView: one file per mode, indexed by modes.pvd
  for (int k = 0; k < 6; ++k)
    EXPECT_TRUE(fs::exists(out / "vtk" / ("mode_00000" + std::to_string(k) + ".vtu")));
  const std::string pvd = read_text(out / "modes.pvd");
  EXPECT_NE(pvd.find("timestep=\"6\""), std::string::npos) << pvd;
  EXPECT_NE(read_text(out / "vtk" / "mode_000000.vtu").find("mode_translation"), std::string::npos);
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"analysis\": \"modal\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"modes\": 6"), std::string::npos) << summary;
}

TEST(ModalCli, FreeBodyReportsRigidBodyModesAsZero) {
  const fs::path dir = fresh_directory("modal_cli_free");
  write_text(dir / "body.yaml", R"(analysis: {type: modal, modes: 6}
nodes:
  - {id: body, position: [0, 0, 0], mass: 2, inertia: [1, 2, 3]}
)");
  const Outcome o = flexdyn("run body.yaml --quiet", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const Csv modes = read_csv(dir / "body_out" / "modes.csv");
  ASSERT_EQ(modes.rows.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(modes.value(i, "frequency"), 0.0);
  EXPECT_NE(read_text(dir / "body_out" / "summary.json").find("\"rigid_body_modes\": 6"),
            std::string::npos);
}

TEST(ModalCli, BucklingWritesLoadFactorsAndTheirShapes) {
  const fs::path dir = fresh_directory("modal_cli_buckling");
  // unit compressive tip load: the factor is the clamped-free Euler load pi^2 EI / (4 L^2)
  write_text(dir / "column.yaml", rod_model("{type: buckling, modes: 2}", 16,
                                            "loads:\n  - {node: tip, force: [-1, 0, 0]}\n"));
  const Outcome o = flexdyn("run column.yaml", dir);
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("load_factor"), std::string::npos) << o.out;
  const fs::path out = dir / "column_out";
  const Csv modes = read_csv(out / "modes.csv");
  EXPECT_EQ(modes.header, "mode,load_factor");
  ASSERT_EQ(modes.rows.size(), 2u);
  const double ei = 2.1e11 * M_PI * 1e-8 / 4.0, euler = M_PI * M_PI * ei / 4.0;
  // two equal factors (bending about y and z); 16 elements of a slender rod: within 0.5 %
  EXPECT_NEAR(modes.value(0, "load_factor"), euler, 5e-3 * euler);
  EXPECT_NEAR(modes.value(1, "load_factor"), modes.value(0, "load_factor"),
              1e-8 * modes.value(0, "load_factor"));
  const Csv shapes = read_csv(out / "mode_shapes.csv");
  EXPECT_EQ(shapes.rows.size(), 2u * 17u);
  EXPECT_EQ(shapes.value(0, "rate"), 0.0);
}

TEST(ModalCli, NonlinearBucklingWithoutAPositiveFactorFailsWithExitOne) {
  const fs::path dir = fresh_directory("modal_cli_tension");
  // a rod in tension has no positive buckling factor to follow the path to
  write_text(dir / "rod.yaml", rod_model("{type: buckling, method: nonlinear}", 4,
                                         "loads:\n  - {node: tip, force: [100, 0, 0]}\n"));
  const Outcome o = flexdyn("run rod.yaml", dir);
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("no positive linear buckling load factor"), std::string::npos) << o.err;
  const std::string summary = read_text(dir / "rod_out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
}

TEST(ModalCli, MasslessFreeNodeIsBadInput) {
  const fs::path dir = fresh_directory("modal_cli_massless");
  write_text(dir / "rod.yaml", R"(analysis: {type: modal}
sections:
  - {id: s, EA: 1.0e4, GA2: 5.0e3, GA3: 5.0e3, GJ: 10.0, EI2: 10.0, EI3: 10.0}
nodes:
  - {id: root, position: [0, 0, 0]}
  - {id: tip, position: [1, 0, 0]}
beams:
  - {id: b, section: s, nodes: [root, tip]}
supports:
  - {node: root, fix: all}
)");
  const Outcome o = flexdyn("run rod.yaml", dir);
  EXPECT_EQ(o.exit_code, 2) << o.out;
  EXPECT_NE(o.err.find("'tip' can translate but has no mass"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace flexdyn::verification
