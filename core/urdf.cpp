// URDF → Model. urdfdom does the parsing; TinyXML (the parser urdfdom itself uses) is read
// alongside for what urdfdom drops: the document order of the joints and the line of every element,
// so that errors point at the line to fix.
#include "core/urdf.hpp"

#include <tinyxml.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/joint.hpp"

namespace cosmos {

namespace {

// Collects urdfdom's console messages instead of letting them go to the terminal.
class MessageCapture : public console_bridge::OutputHandler {
 public:
  MessageCapture() { console_bridge::useOutputHandler(this); }
  ~MessageCapture() override { console_bridge::restorePreviousOutputHandler(); }
  MessageCapture(const MessageCapture&) = delete;
  MessageCapture& operator=(const MessageCapture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

// A joint as written: its parent and child link names (empty when the element is missing, which
// urdfdom reports).
struct JointEdge {
  std::string name, parent, child;
  int line = 0;
};

// What TinyXML tells about the document: element lines, the joint order and the joint graph.
struct XmlIndex {
  int robotLine = 0;
  std::map<std::string, int> linkLine, jointLine;
  std::map<std::string, int> jointOrder;  // joint name → position in the document
  std::vector<JointEdge> joints;          // in document order
};

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path, 0, "", std::string("cannot open file: ") + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// urdfdom accepts "nan" and "inf" or silently drops a malformed <inertial>; the numbers are checked
// here, on the text, so the error names the element.
void checkInertialNumbers(const std::string& path, const std::string& link, const TiXmlElement& e) {
  const TiXmlElement* inertial = e.FirstChildElement("inertial");
  if (inertial == nullptr) return;
  const std::string where = "link '" + link + "'";
  auto check = [&](const TiXmlElement* el, const char* tag, const char* attr) {
    if (el == nullptr) return;
    const char* text = el->Attribute(attr);
    if (text == nullptr) return;
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(value)) {
      throw LoadError(
          path, el->Row(), where,
          std::string("<") + tag + " " + attr + "=\"" + text + "\"> is not a finite number");
    }
  };
  check(inertial->FirstChildElement("mass"), "mass", "value");
  for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
    check(inertial->FirstChildElement("inertia"), "inertia", a);
  }
}

XmlIndex indexDocument(const std::string& path, const std::string& xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    throw LoadError(path, doc.ErrorRow(), "", std::string("malformed XML: ") + doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Value()) != "robot") {
    throw LoadError(
        path, robot ? robot->Row() : 0, "",
        "the root element must be <robot>, not <" + std::string(robot ? robot->Value() : "") + ">");
  }
  XmlIndex index;
  index.robotLine = robot->Row();
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    const std::string tag = e->Value();
    if (name == nullptr) {
      if (tag == "link" || tag == "joint") {
        throw LoadError(path, e->Row(), "<" + tag + ">", "missing the name attribute");
      }
      continue;
    }
    if (tag == "link") {
      index.linkLine[name] = e->Row();
      checkInertialNumbers(path, name, *e);
    }
    if (tag != "joint") continue;
    index.jointLine[name] = e->Row();
    index.jointOrder.emplace(name, static_cast<int>(index.jointOrder.size()));
    auto linkOf = [&](const char* tag) {
      const TiXmlElement* el = e->FirstChildElement(tag);
      const char* link = el ? el->Attribute("link") : nullptr;
      return std::string(link ? link : "");
    };
    index.joints.push_back({name, linkOf("parent"), linkOf("child"), e->Row()});
    const char* type = e->Attribute("type");
    const std::string t = type ? type : "";
    const std::string where = "joint '" + std::string(name) + "'";
    if (t == "planar") {
      throw LoadError(path, e->Row(), where, "planar joints are not supported",
                      "model the plane with two prismatic joints and a revolute one");
    }
    if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed" &&
        t != "floating") {
      throw LoadError(path, e->Row(), where, "unknown joint type '" + t + "'",
                      "use revolute, continuous, prismatic, fixed or floating");
    }
  }
  return index;
}

// urdfdom builds whatever graph the joints describe: a link with two parent joints is walked twice,
// and a loop becomes a cycle of shared_ptr (Link::child_links) that is never freed, whether urdfdom
// then finds a root or not. The graph is checked here, on the text, before urdfdom sees it.
void checkTree(const std::string& path, const std::vector<JointEdge>& joints) {
  const std::string hint = "a URDF is a tree: closed kinematic chains are not supported";
  std::map<std::string, std::size_t> parentJoint;  // link → the joint it is the child of
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointEdge& j = joints[k];
    if (j.parent.empty() || j.child.empty()) continue;
    const std::string where = "joint '" + j.name + "'";
    if (j.parent == j.child) {
      throw LoadError(path, j.line, where,
                      "link '" + j.child + "' is both its parent and its child",
                      "a joint connects two different links");
    }
    const auto [it, added] = parentJoint.emplace(j.child, k);
    if (!added) {
      const JointEdge& first = joints[it->second];
      throw LoadError(path, j.line, where,
                      "link '" + j.child + "' is already the child of joint '" + first.name +
                          "' on line " + std::to_string(first.line),
                      hint + "; give each link one parent joint");
    }
  }
  // Every link has one parent at most: walking up from each link either ends at a root or comes
  // back to a link of the same walk, a loop. Links already walked are not walked again: O(joints).
  std::map<std::string, char> state;  // 1: on the current walk, 2: done
  auto parentOf = [&](const std::string& link) -> const JointEdge* {
    const auto it = parentJoint.find(link);
    return it == parentJoint.end() ? nullptr : &joints[it->second];
  };
  for (const JointEdge& start : joints) {
    if (start.child.empty()) continue;
    for (const JointEdge* j = parentOf(start.child); j != nullptr; j = parentOf(j->parent)) {
      char& s = state[j->child];
      if (s == 2) break;
      if (s == 1) {
        // j is on the loop: name the loop's joint written last, the one that closes it.
        const JointEdge* last = j;
        for (const JointEdge* k = parentOf(j->parent); k != j; k = parentOf(k->parent)) {
          last = std::max(last, k);  // joints is in document order
        }
        throw LoadError(
            path, last->line, "joint '" + last->name + "'",
            "closes a kinematic loop: its child link '" + last->child + "' is also its ancestor",
            hint + "; remove one joint of the loop");
      }
      s = 1;
    }
    for (const JointEdge* j = parentOf(start.child); j != nullptr && state[j->child] == 1;
         j = parentOf(j->parent)) {
      state[j->child] = 2;
    }
  }
}

SE3 toSE3(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {q.normalized().toRotationMatrix(),
          Vector3(pose.position.x, pose.position.y, pose.position.z)};
}

bool isFinite(const SE3& X) { return X.R.allFinite() && X.p.allFinite(); }

class Builder {
 public:
  Builder(const std::string& path, const XmlIndex& index, Model& model)
      : path_(path), index_(index), model_(model) {}

  // Adds the tree below `root` (placed at X_body_root on `body`) depth first, siblings in document
  // order, with an explicit stack: a deep chain does not recurse once per level.
  void visit(const urdf::Link& root, int body, const SE3& X_body_root) {
    struct Pending {
      const urdf::Joint* joint;
      int body;         // the body its parent link is on
      SE3 X_body_link;  // the parent link's placement on it
    };
    std::vector<Pending> stack;
    auto addLink = [&](const urdf::Link& link, int linkBody, const SE3& X_body_link) {
      const int line = lineOf(index_.linkLine, link.name);
      model_.addFrame(link.name, linkBody, X_body_link);
      if (link.inertial) {
        model_.appendInertia(linkBody, linkInertia(link, line).expressedIn(X_body_link));
      }
      checkGeometry(link, line);
      std::vector<const urdf::Joint*> joints;
      for (const urdf::JointSharedPtr& joint : link.child_joints) joints.push_back(joint.get());
      // Reverse document order: the first child joint is popped first.
      std::sort(joints.begin(), joints.end(), [&](const auto* a, const auto* b) {
        return index_.jointOrder.at(a->name) > index_.jointOrder.at(b->name);
      });
      for (const urdf::Joint* joint : joints) stack.push_back({joint, linkBody, X_body_link});
    };
    addLink(root, body, X_body_root);
    while (!stack.empty()) {
      const Pending p = stack.back();
      stack.pop_back();
      const auto [childBody, X_body_child] = visitJoint(*p.joint, p.body, p.X_body_link);
      addLink(*linkNamed(p.joint->child_link_name), childBody, X_body_child);
    }
  }

  int lineOf(const std::map<std::string, int>& lines, const std::string& name) const {
    const auto it = lines.find(name);
    return it == lines.end() ? 0 : it->second;
  }

  urdf::LinkConstSharedPtr linkNamed(const std::string& name) const {
    const auto it = links_->find(name);
    return it->second;
  }
  void setLinks(const std::map<std::string, urdf::LinkSharedPtr>* links) { links_ = links; }

 private:
  // Adds the joint below a link placed at X_body_link on `body`; returns the body its child link is
  // on and the child link's placement there.
  std::pair<int, SE3> visitJoint(const urdf::Joint& joint, int body, const SE3& X_body_link) {
    const int line = lineOf(index_.jointLine, joint.name);
    const std::string where = "joint '" + joint.name + "'";
    const SE3 X_link_joint = toSE3(joint.parent_to_joint_origin_transform);
    if (!isFinite(X_link_joint)) throw LoadError(path_, line, where, "origin is not finite");
    const SE3 placement = X_body_link * X_link_joint;
    if (joint.type == urdf::Joint::FIXED) return {body, placement};
    if (joint.type == urdf::Joint::FLOATING) {
      throw LoadError(path_, line, where, "a floating joint is only supported from the root link",
                      "make the floating joint's parent the URDF root (e.g. a link named 'world')");
    }
    const Vector3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      throw LoadError(path_, line, where, "joint axis is zero or not finite",
                      "give <axis xyz=\"...\"/> a nonzero direction");
    }
    JointLimits limits;
    if (joint.limits) {
      const urdf::JointLimits& l = *joint.limits;
      if (joint.type != urdf::Joint::CONTINUOUS) {
        if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper) {
          throw LoadError(path_, line, where,
                          "position limits must be finite with lower <= upper (lower " +
                              std::to_string(l.lower) + ", upper " + std::to_string(l.upper) + ")");
        }
        limits.lower = l.lower;
        limits.upper = l.upper;
      }
      if (l.velocity < 0 || l.effort < 0 || std::isnan(l.velocity) || std::isnan(l.effort)) {
        throw LoadError(path_, line, where, "velocity and effort limits must be >= 0");
      }
      if (l.velocity > 0) limits.velocity = l.velocity;  // 0 means "not given"
      if (l.effort > 0) limits.effort = l.effort;
    }
    const JointType type =
        joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    const int child = model_.addBody(body, type, axis.normalized(), placement, Inertia{},
                                     joint.child_link_name, joint.name, limits);
    return {child, SE3{}};
  }

  // The link's spatial inertia in its own frame, validated.
  Inertia linkInertia(const urdf::Link& link, int line) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "'";
    Matrix3 Ic;
    Ic << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const SE3 X = toSE3(in.origin);
    if (!std::isfinite(in.mass) || !Ic.allFinite() || !isFinite(X)) {
      throw LoadError(path_, line, where, "inertial values are not finite");
    }
    if (in.mass < 0) {
      throw LoadError(path_, line, where, "negative mass " + std::to_string(in.mass) + " kg");
    }
    const Matrix3 I = X.R * Ic * X.R.transpose();  // about the COM, in link axes
    const Eigen::SelfAdjointEigenSolver<Matrix3> eig(I);
    const Vector3 d = eig.eigenvalues();  // principal moments, ascending
    const double tol = 1e-12 * std::max(1.0, d.cwiseAbs().maxCoeff());
    if (d[0] < -tol) {
      std::ostringstream s;
      s << "rotational inertia is indefinite (principal moments " << d[0] << ", " << d[1] << ", "
        << d[2] << " kg·m²)";
      throw LoadError(path_, line, where, s.str(),
                      "an inertia tensor must be positive semi-definite: check ixx..izz and the "
                      "products of inertia");
    }
    std::string issues;
    if (in.mass == 0 && d[2] > 0) issues = "zero mass with nonzero rotational inertia";
    if (d[0] + d[1] < d[2] - tol) {
      issues += std::string(issues.empty() ? "" : "; ") +
                "principal moments violate the triangle inequality";
    }
    if (!issues.empty()) {
      model_.warnings.push_back(path_ + ":" + std::to_string(line) + ": " + where + ": " + issues +
                                ": not a physical rigid body; loaded as given");
    }
    return Inertia::fromMassComInertia(in.mass, X.p, I);
  }

  void checkGeometry(const urdf::Link& link, int line) const {
    auto check = [&](const urdf::GeometrySharedPtr& g, const char* kind) {
      if (!g || g->type != urdf::Geometry::MESH) return;
      const auto& mesh = static_cast<const urdf::Mesh&>(*g);
      const std::string file = resolveUrdfResource(path_, mesh.filename);
      if (!std::filesystem::exists(file)) {
        throw LoadError(
            path_, line, "link '" + link.name + "'",
            std::string(kind) + " mesh '" + mesh.filename + "' not found (looked at " + file + ")",
            "mesh paths are relative to the URDF file's folder");
      }
    };
    for (const auto& c : link.collision_array) check(c->geometry, "collision");
    for (const auto& v : link.visual_array) check(v->geometry, "visual");
  }

  const std::string& path_;
  const XmlIndex& index_;
  Model& model_;
  const std::map<std::string, urdf::LinkSharedPtr>* links_ = nullptr;
};

// M(q) at the neutral configuration must be positive definite. Checked in O(bodies) without
// forming M (a 10 000-link chain's M alone is 800 MB):
// - the diagonal M_kk = S_kᵀ Iᶜ_i S_k + armature_k from the composite inertias Iᶜ (crba) names a
//   joint that nothing it moves has inertia along;
// - the articulated-body pivots D_i = S_iᵀ Iᵃ_i S_i + armature_i (aba, Featherstone 2008, Table
//   7.1) decide the rest: M = L D Lᵀ with L unit block-triangular and D = diag(D_i) (the
//   innovations factorization, Rodriguez, Jain & Kreutz-Delgado, IJRR 1991), so M ≻ 0 iff every
//   D_i ≻ 0 (Sylvester's law of inertia). Swept from the leaves, the first singular D_i is the
//   joint to fix.
void checkInertiaMatrix(const std::string& path, const XmlIndex& index, const Model& model) {
  using Matrix6N = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
  using MatrixN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  const VectorX q = model.neutralConfiguration();
  std::vector<SE3> X(static_cast<std::size_t>(model.nbodies));  // X_λ(i),i
  for (int i = 1; i < model.nbodies; ++i) X[i] = placementInParent(model, i, q);
  auto fail = [&](int i, const std::string& reason, const std::string& hint) {
    const std::string& joint = model.jointName[i];
    const auto it = index.jointLine.find(joint);
    throw LoadError(path, it == index.jointLine.end() ? 0 : it->second, "joint '" + joint + "'",
                    reason, hint);
  };
  std::vector<Inertia> Ic(model.inertia);
  VectorX diagonal(model.nv);
  for (int i = model.nbodies - 1; i > 0; --i) {
    for (int k = model.idxV[i]; k < model.idxV[i] + model.nvJoint[i]; ++k) {
      diagonal[k] =
          model.motionSubspace[k].dot(Ic[i] * model.motionSubspace[k]) + model.armature[k];
    }
    if (model.parent[i] > 0) Ic[model.parent[i]] += Ic[i].expressedIn(X[i]);
  }
  const double tol = 1e-12 * std::max(1.0, diagonal.cwiseAbs().maxCoeff());
  for (int k = 0; k < model.nv; ++k) {
    if (diagonal[k] <= tol) {
      fail(model.bodyOfDof[k],
           "nothing it moves has inertia along its motion, so M(q) would be singular",
           "give the links below this joint a mass and inertia");
    }
  }
  std::vector<Matrix6> Ia(static_cast<std::size_t>(model.nbodies));
  for (int i = 1; i < model.nbodies; ++i) Ia[i] = model.inertia[i].matrix();
  for (int i = model.nbodies - 1; i > 0; --i) {
    const int iv = model.idxV[i];
    const int n = model.nvJoint[i];
    Matrix6N S(6, n);
    for (int k = 0; k < n; ++k) S.col(k) = model.motionSubspace[iv + k];
    const Matrix6N U = Ia[i] * S;
    MatrixN D = S.transpose() * U;
    D.diagonal() += model.armature.segment(iv, n);
    if (Eigen::SelfAdjointEigenSolver<MatrixN>(D).eigenvalues()[0] <= tol) {
      fail(i, "M(q) is singular at the neutral configuration",
           "check the inertias of the links near the end of the chain");
    }
    if (model.parent[i] > 0) {
      Ia[model.parent[i]] += expressInertiaMatrixIn(X[i], Ia[i] - U * D.inverse() * U.transpose());
    }
  }
}

}  // namespace

std::string resolveUrdfResource(const std::string& urdfPath, const std::string& uri) {
  if (uri.rfind("package://", 0) == 0) {
    throw LoadError(urdfPath, 0, "", "package:// URIs are not resolved: '" + uri + "'",
                    "write mesh paths relative to the URDF file");
  }
  std::string file = uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri;
  const std::filesystem::path p(file);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(urdfPath).parent_path() / p).lexically_normal().string();
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  const std::string xml = readFile(path);
  const XmlIndex index = indexDocument(path, xml);
  checkTree(path, index.joints);
  // urdfdom's links own their children (Link::child_links): freeing a deep chain from its root
  // would run one nested destructor per level. The builder walks child_joints, so the ownership is
  // dropped first, on every way out.
  struct ReleaseChildLinks {
    urdf::ModelInterfaceSharedPtr model;
    ~ReleaseChildLinks() {
      if (model) {
        for (const auto& [name, link] : model->links_) link->child_links.clear();
      }
    }
  } guard;
  urdf::ModelInterfaceSharedPtr& urdfModel = guard.model;
  {
    MessageCapture capture;
    urdfModel = urdf::parseURDF(xml);
    if (!urdfModel) {
      throw LoadError(path, 0, "",
                      "urdfdom rejected the file: " +
                          (capture.messages.empty() ? "no reason given" : capture.messages));
    }
  }
  Model model;
  model.name = urdfModel->getName();
  model.sourceFile = path;
  Builder builder(path, index, model);
  builder.setLinks(&urdfModel->links_);

  const urdf::LinkConstSharedPtr root = urdfModel->getRoot();
  const bool floatingInFile =
      root->child_joints.size() == 1 && root->child_joints[0]->type == urdf::Joint::FLOATING;
  if (floatingInFile) {
    const urdf::Joint& j = *root->child_joints[0];
    model.bodyName[0] = root->name;
    model.addFrame(root->name, 0, SE3{});
    const SE3 placement = toSE3(j.parent_to_joint_origin_transform);
    const int base = model.addBody(0, JointType::Floating, Vector3::Zero(), placement, Inertia{},
                                   j.child_link_name, j.name);
    builder.visit(*builder.linkNamed(j.child_link_name), base, SE3{});
  } else if (options.floatingBase) {
    const int base = model.addBody(0, JointType::Floating, Vector3::Zero(), SE3{}, Inertia{},
                                   root->name, "root_joint");
    builder.visit(*root, base, SE3{});
  } else {
    model.bodyName[0] = root->name;
    builder.visit(*root, 0, SE3{});
  }
  if (model.nv == 0) {
    throw LoadError(path, index.robotLine, "robot '" + model.name + "'",
                    "no movable joint is reachable from the root link '" + root->name + "'",
                    "a COSMOS robot needs at least one revolute, continuous, prismatic or floating "
                    "joint");
  }
  checkInertiaMatrix(path, index, model);
  return model;
}

}  // namespace cosmos
