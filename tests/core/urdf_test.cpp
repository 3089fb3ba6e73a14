// Loading URDF: the bundled models load with the documented structure; bad input gets a LoadError
// naming the file, the line, the element and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/urdf.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

TEST(UrdfBundled, StructureOfEveryModel) {
  struct Expect {
    std::string file;
    int nq, nv;
    bool floating;
  };
  for (const Expect& e :
       {Expect{"puma560.urdf", 6, 6, false}, Expect{"panda.urdf", 7, 7, false},
        Expect{"panda_hand.urdf", 7, 7, false}, Expect{"planar3.urdf", 3, 3, false},
        Expect{"space_robot.urdf", 25, 24, true}}) {
    const Model model = test::loadRobot(e.file);
    EXPECT_EQ(model.nq, e.nq) << e.file;
    EXPECT_EQ(model.nv, e.nv) << e.file;
    EXPECT_EQ(model.hasFloatingBase(), e.floating) << e.file;
    for (int i = 1; i < model.nbodies; ++i) EXPECT_LT(model.parent[i], i) << e.file;
  }
}

TEST(UrdfBundled, PumaLoadsUnchangedWithWarningsNamingTheLinks) {
  const Model model = test::loadRobot("puma560.urdf");
  ASSERT_EQ(model.warnings.size(), 2u);
  EXPECT_NE(model.warnings[0].find("link 'link1': zero mass with nonzero rotational inertia"),
            std::string::npos)
      << model.warnings[0];
  EXPECT_NE(model.warnings[1].find("link 'link3': principal moments violate the triangle"),
            std::string::npos)
      << model.warnings[1];
  EXPECT_NE(model.warnings[0].find("puma560.urdf:"), std::string::npos);
}

TEST(UrdfBundled, JointOrderIsDocumentOrderAndFixedLinksAreFrames) {
  const Model model = test::loadRobot("panda_hand.urdf");
  for (int i = 1; i <= 7; ++i) EXPECT_EQ(model.jointName[i], "panda_joint" + std::to_string(i));
  // The hand and fingers are fixed: merged into link 7's body, kept as frames.
  const int tcp = model.frameIndex("panda_hand_tcp");
  ASSERT_GE(tcp, 0);
  EXPECT_EQ(model.frames[tcp].body, 7);
  EXPECT_NEAR(model.effortLimit[0], 87.0, 0);
  EXPECT_NEAR(model.velocityLimit[6], 2.61, 0);
  EXPECT_NEAR(model.upperPosition[3], -0.0698, 0);
  // Hand (0.73 kg) and fingers (2 × 0.015 kg) are merged into body 7.
  EXPECT_NEAR(model.inertia[7].m, 0.735522 + 0.76, 1e-12);
}

TEST(UrdfBundled, SpaceRobotTreeOrder) {
  const Model model = test::loadRobot("space_robot.urdf");
  EXPECT_EQ(model.jointType[1], JointType::Floating);
  EXPECT_EQ(model.jointName[2], "torso_joint1");
  EXPECT_EQ(model.jointName[6], "left_joint1");
  EXPECT_EQ(model.jointName[13], "right_joint1");
  // Both arms hang on the last torso body.
  EXPECT_EQ(model.parent[6], 5);
  EXPECT_EQ(model.parent[13], 5);
  EXPECT_EQ(model.subtreeEnd[5], model.nbodies);
}

TEST(UrdfBundled, FloatingBaseOnRequest) {
  UrdfOptions options;
  options.floatingBase = true;
  const Model model = loadUrdf(std::string(COSMOS_ROBOTS_DIR) + "/panda.urdf", options);
  EXPECT_EQ(model.nq, 14);
  EXPECT_EQ(model.nv, 13);
  EXPECT_TRUE(model.hasFloatingBase());
}

// Writes a URDF into a fresh temporary folder and loads it, returning the error message.
class UrdfErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("cosmos_urdf_test_" +
           std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::string loadError(const std::string& xml) {
    const std::string path = (dir / "robot.urdf").string();
    std::ofstream(path) << xml;
    try {
      loadUrdf(path);
    } catch (const LoadError& e) {
      return e.what();
    }
    return "no error";
  }

  // A two-link arm; the pieces in braces are substituted by the tests.
  static std::string arm(const std::string& inertial2 = kGoodInertial,
                         const std::string& joint2 = kGoodJoint, const std::string& extra = "") {
    return R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="link1">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="link2">
    )" + inertial2 +
           R"(
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  )" + joint2 +
           extra + R"(
</robot>
)";
  }
  static inline const std::string kGoodInertial =
      R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
  static inline const std::string kGoodJoint = R"(<joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>)";

  std::filesystem::path dir;
};

TEST_F(UrdfErrors, GoodArmLoads) { EXPECT_EQ(loadError(arm()), "no error"); }

TEST_F(UrdfErrors, MissingFile) {
  try {
    loadUrdf((dir / "nope.urdf").string());
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.urdf: cannot open file"), std::string::npos);
  }
}

TEST_F(UrdfErrors, MalformedXmlNamesTheLine) {
  const std::string msg = loadError("<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  EXPECT_NE(msg.find("robot.urdf:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed XML"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, NegativeMass) {
  const std::string msg = loadError(arm(
      R"(<inertial><mass value="-2"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"));
  EXPECT_NE(msg.find("robot.urdf:7: link 'link2': negative mass -2"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, IndefiniteInertia) {
  const std::string msg = loadError(arm(
      R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0.5" ixz="0" iyz="0"/></inertial>)"));
  EXPECT_NE(msg.find("link 'link2': rotational inertia is indefinite"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, NonFiniteInertia) {
  const std::string msg = loadError(arm(
      R"(<inertial><mass value="1"/><inertia ixx="nan" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"));
  EXPECT_NE(msg.find("robot.urdf:8: link 'link2': <inertia ixx=\"nan\"> is not a finite number"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, TriangleInequalityIsAWarning) {
  const std::string path = (dir / "robot.urdf").string();
  std::ofstream(path) << arm(
      R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>)");
  const Model model = loadUrdf(path);
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_NE(model.warnings[0].find("link 'link2': principal moments violate"), std::string::npos);
}

TEST_F(UrdfErrors, ZeroAxis) {
  const std::string msg = loadError(arm(kGoodInertial, R"(<joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>)"));
  EXPECT_NE(msg.find("robot.urdf:14: joint 'j2': joint axis is zero"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, UnknownJointType) {
  const std::string msg = loadError(arm(kGoodInertial, R"(<joint name="j2" type="hinge">
    <parent link="link1"/><child link="link2"/>
  </joint>)"));
  EXPECT_NE(msg.find("robot.urdf:14: joint 'j2': unknown joint type 'hinge' (hint: use revolute"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, PlanarJointIsNotSupported) {
  const std::string msg = loadError(arm(kGoodInertial, R"(<joint name="j2" type="planar">
    <parent link="link1"/><child link="link2"/>
  </joint>)"));
  EXPECT_NE(msg.find("joint 'j2': planar joints are not supported"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, MassLessSubtreeMakesMSingular) {
  const std::string msg = loadError(arm("<!-- no inertial -->"));
  EXPECT_NE(msg.find("robot.urdf:14: joint 'j2': nothing it moves has inertia"), std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, MissingMesh) {
  const std::string msg = loadError(
      arm(kGoodInertial +
          R"(<collision><geometry><mesh filename="meshes/link2.stl"/></geometry></collision>)"));
  EXPECT_NE(msg.find("link 'link2': collision mesh 'meshes/link2.stl' not found"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, PackageUriGetsAHint) {
  const std::string msg = loadError(
      arm(kGoodInertial +
          R"(<visual><geometry><mesh filename="package://arm/link2.stl"/></geometry></visual>)"));
  EXPECT_NE(msg.find("package:// URIs are not resolved"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hint:"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, FloatingJointBelowTheRoot) {
  const std::string msg = loadError(arm(kGoodInertial, R"(<joint name="j2" type="floating">
    <parent link="link1"/><child link="link2"/>
  </joint>)"));
  EXPECT_NE(msg.find("joint 'j2': a floating joint is only supported from the root link"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, UrdfdomRejectionIsReported) {
  // Two roots: urdfdom refuses the tree; its reason is passed on.
  const std::string msg = loadError(arm(kGoodInertial, "", "<link name=\"stray\"/>"));
  EXPECT_NE(msg.find("urdfdom rejected the file"), std::string::npos) << msg;
}

TEST_F(UrdfErrors, CoaxialJointsOnAMasslessLinkMakeMSingular) {
  // j1 and j2 turn about the same axis and link1 has no inertia: M = [[a, a], [a, a]], whose
  // diagonal is positive; the articulated-body pivot of j1 is the zero one.
  const std::string msg = loadError(R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/><link name="link1"/>
  <link name="link2">)" + kGoodInertial +
                                    R"(</link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="link1"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="link1"/><child link="link2"/><axis xyz="0 0 1"/></joint>
</robot>
)");
  EXPECT_EQ(msg, (dir / "robot.urdf").string() +
                     ":5: joint 'j1': M(q) is singular at the neutral configuration (hint: check "
                     "the inertias of the links near the end of the chain)");
}

// Robots without a movable joint, and joint graphs that are not trees: a LoadError each (they
// crashed the loader, or were loaded with a link twice).
TEST_F(UrdfErrors, OneLinkRobotHasNoMovableJoint) {
  const std::string msg = loadError("<robot name=\"x\">\n  <link name=\"base\">" + kGoodInertial +
                                    "</link>\n</robot>\n");
  EXPECT_EQ(msg,
            (dir / "robot.urdf").string() +
                ":1: robot 'x': no movable joint is reachable from the root link 'base' (hint: "
                "a COSMOS robot needs at least one revolute, continuous, prismatic or "
                "floating joint)");
}

TEST_F(UrdfErrors, AllFixedChainHasNoMovableJoint) {
  const std::string msg =
      loadError(R"(<robot name="x">
  <link name="base"/><link name="a">)" +
                kGoodInertial + R"(</link><link name="b">)" + kGoodInertial + R"(</link>
  <joint name="j1" type="fixed"><parent link="base"/><child link="a"/></joint>
  <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
)");
  EXPECT_NE(msg.find("robot.urdf:1: robot 'x': no movable joint is reachable from the root link "
                     "'base'"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, JointWhoseChildIsTheRootClosesALoop) {
  const std::string msg = loadError(arm(kGoodInertial, kGoodJoint, R"(
  <joint name="j3" type="fixed"><parent link="link2"/><child link="base"/></joint>)"));
  EXPECT_NE(msg.find("robot.urdf:18: joint 'j3': closes a kinematic loop: its child link 'base' "
                     "is also its ancestor (hint: a URDF is a tree: closed kinematic chains are "
                     "not supported; remove one joint of the loop)"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, LoopBesideTheTreeIsFound) {
  // urdfdom accepts this one: 'base' is the only root, the loop link1 → link2 → link1 hangs on
  // nothing.
  const std::string msg =
      loadError(R"(<robot name="x">
  <link name="base"/><link name="link1">)" +
                kGoodInertial + R"(</link><link name="link2">)" + kGoodInertial + R"(</link>
  <joint name="j1" type="revolute"><parent link="link2"/><child link="link1"/></joint>
  <joint name="j2" type="revolute"><parent link="link1"/><child link="link2"/></joint>
</robot>
)");
  EXPECT_NE(msg.find("robot.urdf:4: joint 'j2': closes a kinematic loop: its child link 'link2' "
                     "is also its ancestor"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, JointWhoseChildIsItsParent) {
  const std::string msg = loadError(arm(kGoodInertial, R"(<joint name="j2" type="revolute">
    <parent link="link2"/><child link="link2"/><axis xyz="0 1 0"/>
  </joint>)"));
  EXPECT_NE(msg.find("robot.urdf:14: joint 'j2': link 'link2' is both its parent and its child "
                     "(hint: a joint connects two different links)"),
            std::string::npos)
      << msg;
}

TEST_F(UrdfErrors, LinkWithTwoParentJoints) {
  const std::string msg = loadError(arm(kGoodInertial, kGoodJoint, R"(
  <joint name="j3" type="fixed"><parent link="base"/><child link="link2"/></joint>)"));
  EXPECT_NE(msg.find("robot.urdf:18: joint 'j3': link 'link2' is already the child of joint 'j2' "
                     "on line 14 (hint: a URDF is a tree: closed kinematic chains are not "
                     "supported; give each link one parent joint)"),
            std::string::npos)
      << msg;
}

TEST(UrdfDeepChain, TenThousandLinksLoad) {
  // The tree is walked with an explicit stack and M(q) is checked without forming it: a chain this
  // deep overflowed the call stack.
  constexpr int kLinks = 10000;
  std::ostringstream xml;
  xml << "<robot name=\"chain\"><link name=\"l0\"/>\n";
  for (int k = 1; k <= kLinks; ++k) {
    xml << "<link name=\"l" << k << "\"><inertial><mass value=\"1\"/><inertia ixx=\"1e-4\" "
        << "iyy=\"1e-4\" izz=\"1e-4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
        << "<joint name=\"j" << k << "\" type=\"revolute\"><parent link=\"l" << k - 1
        << "\"/><child link=\"l" << k << "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 1 0\"/>"
        << "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
  }
  xml << "</robot>\n";
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "cosmos_urdf_test_deep_chain.urdf";
  std::ofstream(path) << xml.str();
  const Model model = loadUrdf(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(model.nq, kLinks);
  EXPECT_EQ(model.nbodies, kLinks + 1);
  EXPECT_EQ(model.parent[kLinks], kLinks - 1);
  EXPECT_EQ(model.jointName[kLinks], "j10000");
  EXPECT_EQ(model.frames.size(), static_cast<std::size_t>(kLinks + 1));
}

}  // namespace
}  // namespace cosmos
