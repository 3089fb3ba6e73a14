#include "core/urdf_writer.hpp"

#include <tinyxml.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"

namespace cosmos {

namespace {

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

TiXmlElement* childNamed(TiXmlElement* robot, const char* tag, const std::string& name) {
  for (TiXmlElement* e = robot->FirstChildElement(tag); e; e = e->NextSiblingElement(tag)) {
    const char* n = e->Attribute("name");
    if (n != nullptr && name == n) return e;
  }
  return nullptr;
}

}  // namespace

std::string urdfWithInertias(const Model& model, const VectorX& viscous) {
  const std::string& path = model.sourceFile;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path, 0, "", "cannot open the model's URDF to write it back");
  std::stringstream text;
  text << in.rdbuf();
  TiXmlDocument doc;
  doc.Parse(text.str().c_str());
  TiXmlElement* robot = doc.RootElement();
  if (doc.Error() || robot == nullptr) {
    throw LoadError(path, doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
  }
  std::map<std::string, int> bodyOfLink;
  for (const Frame& f : model.frames) bodyOfLink.emplace(f.name, f.body);
  for (const auto& [link, body] : bodyOfLink) {
    TiXmlElement* e = childNamed(robot, "link", link);
    if (body == 0 || e == nullptr) continue;
    if (TiXmlElement* old = e->FirstChildElement("inertial")) e->RemoveChild(old);
    if (model.bodyName[body] != link) continue;
    const Inertia& Y = model.inertia[body];
    if (!(Y.m > 0.0)) {
      throw LoadError(path, e->Row(), "link '" + link + "'",
                      "mass " + number(Y.m) + " kg cannot be written as a URDF <inertial>");
    }
    // Ī = I_c + m (cᵀc E − c cᵀ) with h = m c (parallel-axis theorem), inverted for I_c.
    const Vector3 c = Y.h / Y.m;
    const Matrix3 Ic = Y.I - Y.m * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
    TiXmlElement inertial("inertial");
    TiXmlElement origin("origin");
    origin.SetAttribute("xyz", number(c.x()) + " " + number(c.y()) + " " + number(c.z()));
    origin.SetAttribute("rpy", "0 0 0");
    TiXmlElement mass("mass");
    mass.SetAttribute("value", number(Y.m));
    TiXmlElement inertia("inertia");
    const char* names[3][3] = {{"ixx", "ixy", "ixz"}, {"", "iyy", "iyz"}, {"", "", "izz"}};
    for (int r = 0; r < 3; ++r) {
      for (int k = r; k < 3; ++k) inertia.SetAttribute(names[r][k], number(Ic(r, k)));
    }
    inertial.InsertEndChild(origin);
    inertial.InsertEndChild(mass);
    inertial.InsertEndChild(inertia);
    if (TiXmlNode* first = e->FirstChild()) {
      e->InsertBeforeChild(first, inertial);
    } else {
      e->InsertEndChild(inertial);
    }
  }
  for (int i = 1; i < model.nbodies && viscous.size() > 0; ++i) {
    TiXmlElement* joint = childNamed(robot, "joint", model.jointName[i]);
    if (joint == nullptr || model.nvJoint[i] != 1) continue;
    TiXmlElement* dynamics = joint->FirstChildElement("dynamics");
    if (dynamics == nullptr) {
      dynamics = joint->InsertEndChild(TiXmlElement("dynamics"))->ToElement();
    }
    dynamics->SetAttribute("damping", number(viscous[model.idxV[i]]));
  }
  TiXmlPrinter printer;
  printer.SetIndent("  ");
  doc.Accept(&printer);
  return printer.CStr();
}

}  // namespace cosmos
