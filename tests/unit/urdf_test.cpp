// The URDF of every design (sim/urdf.hpp), parsed by urdfdom (the parser of check_urdf, ROS and
// RViz), against the simulator's own bodies and joints read back from ODE (describe_robot):
// masses, centres of mass, inertias, joint anchors, axes, limits, efforts, speeds and losses
// agree within 1e-9 for all 4096 designs.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <map>
#include <string>

#include "sim/robot_model.hpp"
#include "sim/simulation.hpp"
#include "sim/urdf.hpp"

namespace {

using namespace robogan;
constexpr double kTol = 1e-9;

// A link's frame origin in the chassis frame (every joint's rpy is 0: frames stay parallel).
urdf::Vector3 origin_of(const urdf::ModelInterface& m, const std::string& link) {
  urdf::Vector3 p(0, 0, 0);
  for (urdf::LinkConstSharedPtr l = m.getLink(link); l && l->parent_joint; l = l->getParent()) {
    const urdf::Pose& o = l->parent_joint->parent_to_joint_origin_transform;
    EXPECT_EQ(o.rotation.x, 0.0);
    EXPECT_EQ(o.rotation.y, 0.0);
    EXPECT_EQ(o.rotation.z, 0.0);
    p = p + o.position;
  }
  return p;
}

void expect_matches_simulator(const Design& d) {
  SCOPED_TRACE(to_string(d));
  const std::string xml = sim::design_urdf(d);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  ASSERT_TRUE(model) << xml;
  EXPECT_EQ(model->getName(), "robogan_" + to_string(d));
  EXPECT_EQ(model->getRoot()->name, "chassis");
  const sim::RobotDescription sim = sim::describe_robot(d);

  // Bodies: one URDF link each, with the same mass, centre of mass and inertia.
  double sim_mass = 0;
  std::map<std::string, bool> seen;
  for (const sim::BodyDescription& b : sim.bodies) {
    SCOPED_TRACE(b.name);
    const urdf::LinkConstSharedPtr link = model->getLink(b.name);
    ASSERT_TRUE(link && link->inertial);
    seen[b.name] = true;
    const urdf::Inertial& in = *link->inertial;
    EXPECT_NEAR(in.mass, b.mass_kg, kTol);
    const urdf::Vector3 com = origin_of(*model, b.name) + in.origin.position;
    EXPECT_NEAR(com.x, b.com_m[0], kTol);
    EXPECT_NEAR(com.y, b.com_m[1], kTol);
    EXPECT_NEAR(com.z, b.com_m[2], kTol);
    const double urdf_inertia[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(urdf_inertia[k], b.inertia_kg_m2[static_cast<std::size_t>(k)], kTol) << "inertia " << k;
    sim_mass += b.mass_kg;
  }
  // The URDF's other links are the massless J1 outputs, one per leg.
  double urdf_mass = 0;
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  for (const auto& l : links) {
    if (l->inertial) urdf_mass += l->inertial->mass;
    if (!seen.count(l->name)) {
      EXPECT_FALSE(l->inertial) << l->name;
      EXPECT_NE(l->name.find("_hip"), std::string::npos) << l->name;
    }
  }
  EXPECT_NEAR(urdf_mass, sim_mass, kTol);
  EXPECT_NEAR(urdf_mass, sim::design_mass_kg(d), kTol);

  // Joints: the same anchors, axes, limits, efforts, speeds and losses.
  ASSERT_EQ(model->joints_.size(), sim.joints.size());
  for (const sim::JointDescription& j : sim.joints) {
    SCOPED_TRACE(j.name);
    const urdf::JointConstSharedPtr uj = model->getJoint(j.name);
    ASSERT_TRUE(uj);
    EXPECT_EQ(uj->type, j.limited ? urdf::Joint::REVOLUTE : urdf::Joint::CONTINUOUS);
    const urdf::Vector3 anchor = origin_of(*model, uj->child_link_name);
    EXPECT_NEAR(anchor.x, j.anchor_m[0], kTol);
    EXPECT_NEAR(anchor.y, j.anchor_m[1], kTol);
    EXPECT_NEAR(anchor.z, j.anchor_m[2], kTol);
    EXPECT_NEAR(uj->axis.x, j.axis[0], kTol);
    EXPECT_NEAR(uj->axis.y, j.axis[1], kTol);
    EXPECT_NEAR(uj->axis.z, j.axis[2], kTol);
    ASSERT_TRUE(uj->limits && uj->dynamics);
    if (j.limited) {
      EXPECT_NEAR(uj->limits->lower, j.lower_rad, kTol);
      EXPECT_NEAR(uj->limits->upper, j.upper_rad, kTol);
    }
    EXPECT_NEAR(uj->limits->effort, j.effort_Nm, kTol);
    EXPECT_NEAR(uj->limits->velocity, j.velocity_rad_s, kTol);
    EXPECT_NEAR(uj->dynamics->damping, j.damping_Nms_rad, kTol);
    EXPECT_NEAR(uj->dynamics->friction, j.friction_Nm, kTol);
  }
}

TEST(Urdf, EveryDesignMatchesTheSimulator) {
  for (int i = 0; i < kDesignCount; ++i) {
    expect_matches_simulator(design_from_index(i));
    if (HasFailure()) break;  // one design's report is enough
  }
}

// What the numbers mean, checked once by hand: the six-leg robot weighs the README's 17.37 kg,
// J3's range is the module's [0.785, 2.356] rad about its pi/2, and a wheel's drive is continuous.
TEST(Urdf, KnownFigures) {
  const urdf::ModelInterfaceSharedPtr legs = urdf::parseURDF(sim::design_urdf(*parse_design("llllll")));
  ASSERT_TRUE(legs);
  EXPECT_NEAR(sim::design_mass_kg(*parse_design("llllll")), 17.374, 0.001);
  const urdf::JointConstSharedPtr knee = legs->getJoint("port0_j3");
  ASSERT_TRUE(knee && knee->limits);
  EXPECT_NEAR(knee->limits->lower, 0.785 - sim::kPi / 2, 1e-12);
  EXPECT_NEAR(knee->limits->upper, 2.356 - sim::kPi / 2, 1e-12);
  EXPECT_NEAR(knee->limits->effort, 13.0 * 0.8, 1e-12);
  const urdf::ModelInterfaceSharedPtr wheels = urdf::parseURDF(sim::design_urdf(*parse_design("wwwwww")));
  ASSERT_TRUE(wheels);
  EXPECT_EQ(wheels->getJoint("port4_drive")->type, urdf::Joint::CONTINUOUS);
  EXPECT_FALSE(wheels->getLink("port4_hip"));
  // An empty design is the chassis alone.
  const urdf::ModelInterfaceSharedPtr none = urdf::parseURDF(sim::design_urdf(Design{}));
  ASSERT_TRUE(none);
  EXPECT_EQ(none->links_.size(), 1u);
  EXPECT_NEAR(none->getRoot()->inertial->mass, sim::kChassisMass_kg, 1e-12);
}

}  // namespace
