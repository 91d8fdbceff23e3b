#include "sim/urdf.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "robogan/hardware.hpp"
#include "sim/robot_model.hpp"

namespace robogan::sim {

namespace {

// A symmetric inertia tensor about a body's centre of mass, kg m^2.
struct Inertia {
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;
};

Inertia principal(int axis, double along, double across) {  // axis 0 x, 1 y, 2 z
  Inertia I{across, 0, 0, across, 0, across};
  (axis == 0 ? I.ixx : axis == 1 ? I.iyy : I.izz) = along;
  return I;
}
// The shapes' inertias as ODE's dMassSet*Total computes them (simulation.cpp builds its bodies
// with those): unit density, then scaled to the mass.
Inertia box(double mass_kg, double x_m, double y_m, double z_m) {
  const double unit = x_m * y_m * z_m, s = mass_kg / unit;
  return {unit / 12 * (y_m * y_m + z_m * z_m) * s, 0, 0, unit / 12 * (x_m * x_m + z_m * z_m) * s, 0,
          unit / 12 * (x_m * x_m + y_m * y_m) * s};
}
Inertia capsule(double mass_kg, int axis, double r_m, double length_m) {
  const double m1 = kPi * r_m * r_m * length_m, m2 = 4.0 / 3.0 * kPi * r_m * r_m * r_m;
  const double ia = m1 * (0.25 * r_m * r_m + 1.0 / 12.0 * length_m * length_m) +
                    m2 * (0.4 * r_m * r_m + 0.375 * r_m * length_m + 0.25 * length_m * length_m);
  const double ib = (m1 * 0.5 + m2 * 0.4) * r_m * r_m;
  const double s = mass_kg / (m1 + m2);
  return principal(axis, ib * s, ia * s);
}
Inertia cylinder(double mass_kg, int axis, double r_m, double length_m) {
  const double m1 = kPi * r_m * r_m * length_m, s = mass_kg / m1;
  return principal(axis, m1 * 0.5 * r_m * r_m * s, m1 * (0.25 * r_m * r_m + 1.0 / 12.0 * length_m * length_m) * s);
}
// R I R^T for a turn by yaw about +z.
Inertia yawed(const Inertia& I, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Inertia o;
  o.ixx = c * c * I.ixx - 2 * c * s * I.ixy + s * s * I.iyy;
  o.iyy = s * s * I.ixx + 2 * c * s * I.ixy + c * c * I.iyy;
  o.ixy = c * s * (I.ixx - I.iyy) + (c * c - s * s) * I.ixy;
  o.ixz = c * I.ixz - s * I.iyz;
  o.iyz = s * I.ixz + c * I.iyz;
  o.izz = I.izz;
  return o;
}

class Writer {
 public:
  std::string out;

  void line(const char* format, ...) __attribute__((format(printf, 2, 3))) {
    char buf[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buf, sizeof buf, format, args);
    va_end(args);
    out += buf;
    out += '\n';
  }
  // Numbers with round-trip precision: the URDF holds the simulator's values exactly.
  static std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);
    return b;
  }
  static std::string xyz(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

  void link_begin(const std::string& name) { line("  <link name=\"%s\">", name.c_str()); }
  void link_end() { line("  </link>"); }
  void inertial(double mass_kg, double cx, double cy, double cz, const Inertia& I) {
    line("    <inertial>");
    line("      <origin xyz=\"%s\" rpy=\"0 0 0\"/>", xyz(cx, cy, cz).c_str());
    line("      <mass value=\"%s\"/>", num(mass_kg).c_str());
    line("      <inertia ixx=\"%s\" ixy=\"%s\" ixz=\"%s\" iyy=\"%s\" iyz=\"%s\" izz=\"%s\"/>", num(I.ixx).c_str(), num(I.ixy).c_str(),
         num(I.ixz).c_str(), num(I.iyy).c_str(), num(I.iyz).c_str(), num(I.izz).c_str());
    line("    </inertial>");
  }
  // geometry: "<box size=.../>" etc.; kind "visual" or "collision".
  void shape(const char* kind, const std::string& origin, const std::string& geometry, const char* material = nullptr) {
    line("    <%s>", kind);
    line("      <origin %s/>", origin.c_str());
    line("      <geometry>%s</geometry>", geometry.c_str());
    if (material) line("      <material name=\"%s\"/>", material);
    line("    </%s>", kind);
  }
  void joint(const std::string& name, const char* type, const std::string& parent, const std::string& child, double x, double y,
             double z, double ax, double ay, double az, const JointSpec* spec, double lo_rad, double hi_rad, const JointLosses& losses) {
    line("  <joint name=\"%s\" type=\"%s\">", name.c_str(), type);
    if (spec) line("    <!-- HEBI %s -->", hebi_name(spec->actuator));
    line("    <parent link=\"%s\"/>", parent.c_str());
    line("    <child link=\"%s\"/>", child.c_str());
    line("    <origin xyz=\"%s\" rpy=\"0 0 0\"/>", xyz(x, y, z).c_str());
    line("    <axis xyz=\"%s\"/>", xyz(ax, ay, az).c_str());
    if (spec) {
      const double effort = spec->torque_Nm * kTorqueScale;
      if (std::string(type) == "continuous")
        line("    <limit effort=\"%s\" velocity=\"%s\"/>", num(effort).c_str(), num(spec->speed_rad_s).c_str());
      else
        line("    <limit lower=\"%s\" upper=\"%s\" effort=\"%s\" velocity=\"%s\"/>", num(lo_rad).c_str(), num(hi_rad).c_str(),
             num(effort).c_str(), num(spec->speed_rad_s).c_str());
      line("    <dynamics damping=\"%s\" friction=\"%s\"/>", num(losses.damping_Nms_rad).c_str(), num(losses.friction_Nm).c_str());
    }
    line("  </joint>");
  }
};

const char* material_of(Module m) {
  switch (m) {
    case Module::kLeg: return "leg";
    case Module::kWheel: return "wheel";
    case Module::kLegWheel: return "legwheel";
    case Module::kNone: break;
  }
  return "chassis";
}

// A wheel disc on link `name` (frame at its centre), axle along (cos a, sin a, 0).
void wheel_link(Writer& w, const std::string& name, double axle_rad, Module module) {
  w.link_begin(name);
  // ODE: a cylinder along the body's y axis, the body turned by yaw = axle - pi/2 about z.
  w.inertial(kWheelMass_kg, 0, 0, 0, yawed(cylinder(kWheelMass_kg, 1, kWheelRadius_m, kWheelWidth_m), axle_rad - kPi / 2));
  const std::string disc = "<cylinder radius=\"" + Writer::num(kWheelRadius_m) + "\" length=\"" + Writer::num(kWheelWidth_m) + "\"/>";
  w.shape("visual", "xyz=\"0 0 0\" rpy=\"" + Writer::xyz(kPi / 2, 0, axle_rad + kPi / 2) + "\"", disc, material_of(module));
  w.shape("collision", "xyz=\"0 0 0\" rpy=\"0 0 0\"", "<sphere radius=\"" + Writer::num(kWheelRadius_m) + "\"/>");
  w.link_end();
}

void leg(Writer& w, int port, bool with_wheel) {
  const PortMount& pm = kPorts[static_cast<std::size_t>(port)];
  const Module module = with_wheel ? Module::kLegWheel : Module::kLeg;
  const double ux = std::cos(pm.outward_rad), uy = std::sin(pm.outward_rad);
  const double L = kLegLink_m, L2 = lower_link_m(with_wheel);
  const std::string p = "port" + std::to_string(port) + "_";
  const std::string rod = "<cylinder radius=\"" + Writer::num(kLegLinkRadius_m) + "\" length=\"";
  // J1: yaw about +z at the hip, 0.10 m above the port; the module's pi/2 is straight out.
  w.joint(p + "j1", "revolute", "chassis", p + "hip", pm.x_m, pm.y_m, kPortZ_m + kHipAbovePort_m, 0, 0, 1, &kLegJ1,
          kLegJ1.lo_rad - kLegJ1Neutral_rad, kLegJ1.hi_rad - kLegJ1Neutral_rad, kX8Losses);
  w.line("  <link name=\"%s\"/>", (p + "hip").c_str());  // J1's output: massless (the simulator's universal joint)
  // J2: pitch about u x z (+ lifts the foot).
  w.joint(p + "j2", "revolute", p + "hip", p + "upper", 0, 0, 0, uy, -ux, 0, &kLegJ2, kLegJ2.lo_rad, kLegJ2.hi_rad, kX8Losses);
  w.link_begin(p + "upper");
  w.inertial(kUpperLinkMass_kg, ux * L / 2, uy * L / 2, 0, yawed(capsule(kUpperLinkMass_kg, 0, kLegLinkRadius_m, L), pm.outward_rad));
  w.shape("visual", "xyz=\"" + Writer::xyz(ux * L / 2, uy * L / 2, 0) + "\" rpy=\"" + Writer::xyz(0, kPi / 2, pm.outward_rad) + "\"",
          rod + Writer::num(L) + "\"/>", material_of(module));
  w.link_end();
  // J3: the knee at the end of the upper link, about u x z (+ swings the foot outward).
  w.joint(p + "j3", "revolute", p + "upper", p + "lower", ux * L, uy * L, 0, uy, -ux, 0, &kLegJ3, kLegJ3.lo_rad - kLegJ3Neutral_rad,
          kLegJ3.hi_rad - kLegJ3Neutral_rad, kX5Losses);
  const double lower_mass_kg = lower_link_mass_kg(with_wheel);
  w.link_begin(p + "lower");
  w.inertial(lower_mass_kg, 0, 0, -L2 / 2, capsule(lower_mass_kg, 2, kLegLinkRadius_m, L2));
  w.shape("visual", "xyz=\"" + Writer::xyz(0, 0, -L2 / 2) + "\" rpy=\"0 0 0\"", rod + Writer::num(L2) + "\"/>", material_of(module));
  if (!with_wheel) {
    const std::string foot = "<sphere radius=\"" + Writer::num(kFootRadius_m) + "\"/>";
    w.shape("visual", "xyz=\"" + Writer::xyz(0, 0, -L2) + "\" rpy=\"0 0 0\"", foot, material_of(module));
    w.shape("collision", "xyz=\"" + Writer::xyz(0, 0, -L2) + "\" rpy=\"0 0 0\"", foot);
  }
  w.link_end();
  if (!with_wheel) return;
  // The leg-wheel's drive at the end of the lower link, its axle along the leg.
  w.joint(p + "drive", "continuous", p + "lower", p + "wheel", 0, 0, -L2, ux, uy, 0, &kWheelDrive, 0, 0, kX8Losses);
  wheel_link(w, p + "wheel", pm.outward_rad, module);
}

void wheel(Writer& w, int port) {
  const PortMount& pm = kPorts[static_cast<std::size_t>(port)];
  const double ux = std::cos(pm.outward_rad), uy = std::sin(pm.outward_rad);
  const std::string p = "port" + std::to_string(port) + "_";
  w.line("  <!-- %s steer (HEBI %s) held pointing forward: rigid, its mass in the chassis' -->", (p + "steer").c_str(),
         hebi_name(kWheelSteer.actuator));
  w.joint(p + "drive", "continuous", "chassis", p + "wheel", pm.x_m + ux * kWheelOutward_m, pm.y_m + uy * kWheelOutward_m,
          kPortZ_m - kWheelDrop_m, 0, 1, 0, &kWheelDrive, 0, 0, kX8Losses);
  wheel_link(w, p + "wheel", kPi / 2, Module::kWheel);
}

}  // namespace

double design_mass_kg(const Design& design) {
  double m = chassis_mass_kg(design);
  for (Module mod : design.ports) {
    if (mod == Module::kLeg) m += kUpperLinkMass_kg + kLowerLinkMass_kg;
    if (mod == Module::kLegWheel) m += kUpperLinkMass_kg + kLegWheelLowerLinkMass_kg + kWheelMass_kg;
    if (mod == Module::kWheel) m += kWheelMass_kg;
  }
  return m;
}

std::string design_urdf(const Design& design) {
  Writer w;
  const std::string name = to_string(design);
  w.line("<?xml version=\"1.0\"?>");
  w.line("<!-- robogan design %s (ports 0-2 left front to back, 3-5 right; README, Designs), robot model version %d", name.c_str(),
         kRobotModelVersion);
  w.line("     (trainer/sim/robot_model.hpp): written by robogan-train urdf. Zero joint angles are the simulator's build pose;");
  w.line("     efforts are the HEBI torque limits x %g as simulated. -->", kTorqueScale);
  w.line("<robot name=\"robogan_%s\">", name.c_str());
  w.line("  <material name=\"chassis\"><color rgba=\"0.35 0.35 0.38 1\"/></material>");
  w.line("  <material name=\"leg\"><color rgba=\"0.8 0.2 0.067 1\"/></material>");
  w.line("  <material name=\"wheel\"><color rgba=\"0 0.467 0.733 1\"/></material>");
  w.line("  <material name=\"legwheel\"><color rgba=\"0 0.6 0.533 1\"/></material>");
  w.link_begin("chassis");
  const double mass_kg = chassis_mass_kg(design);
  w.inertial(mass_kg, 0, 0, 0, box(mass_kg, kChassisSizeX_m, kChassisSizeY_m, kChassisSizeZ_m));
  const std::string plate = "<box size=\"" + Writer::xyz(kChassisSizeX_m, kChassisSizeY_m, kChassisSizeZ_m) + "\"/>";
  w.shape("visual", "xyz=\"0 0 0\" rpy=\"0 0 0\"", plate, "chassis");
  w.shape("collision", "xyz=\"0 0 0\" rpy=\"0 0 0\"", plate);
  w.link_end();
  for (int port = 0; port < kPortCount; ++port) {
    switch (design.ports[static_cast<std::size_t>(port)]) {
      case Module::kLeg: leg(w, port, false); break;
      case Module::kLegWheel: leg(w, port, true); break;
      case Module::kWheel: wheel(w, port); break;
      case Module::kNone: break;
    }
  }
  w.line("</robot>");
  return w.out;
}

}  // namespace robogan::sim
