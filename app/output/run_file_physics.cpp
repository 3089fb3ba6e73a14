// The run file's keys of the plant's contact and constraints (worlds/RUN_FORMAT.md): the world's
// constraints as the plant holds them, and per sample the contacts (point and force) and the
// constraint forces λ. Nothing is written for a world without solid obstacles or constraints.

#include <cmath>

#include "app/output/run_file.hpp"

namespace cosmos {

using nlohmann::json;

void addPhysicsKeys(json& doc, const Episode& episode, const EpisodeResult& result) {
  const WorldSpec& w = episode.world();
  const Recording& rec = result.recording;
  const int n = rec.samples();
  json& samples = doc["samples"];
  if (rec.contact) {
    json rows = json::array();
    for (int k = 0; k < n; ++k) {
      json row = json::array();
      for (int c = rec.contactBegin[k]; c < rec.contactBegin[k + 1]; ++c) {
        const RecordedContact& a = rec.contacts[c];
        row.push_back({a.body, a.obstacle, a.point.x(), a.point.y(), a.point.z(), a.force.x(),
                       a.force.y(), a.force.z()});
      }
      rows.push_back(row);
    }
    samples["contact_columns"] = {"link", "obstacle", "x",       "y",
                                  "z",    "force_x",  "force_y", "force_z"};
    samples["contacts"] = rows;
  }
  if (w.constraints.empty()) return;
  // The plant's constraints: the held origin and orientation resolved at the start (a `where`,
  // or the start placement), as app/run/ builds them.
  const std::vector<PointConstraint> held =
      makeConstraints(episode.model(), w.constraints, w.robot.q0);
  json constraints = json::array();
  for (std::size_t k = 0; k < held.size(); ++k) {
    const PointConstraint& c = held[k];
    const Eigen::Quaterniond& o = c.orientation;
    constraints.push_back({{"frame", w.constraints[k].frame},
                           {"axes", c.axes},
                           {"position", {c.position.x(), c.position.y(), c.position.z()}},
                           {"orientation", {o.w(), o.x(), o.y(), o.z()}}});
  }
  doc["constraints"] = constraints;
  json lambda = json::array();
  for (int k = 0; k < n; ++k) {
    json row = json::array();
    for (int c = 0; c < rec.constraintRows; ++c) {
      const double x = rec.constraintForce[static_cast<std::size_t>(k * rec.constraintRows + c)];
      row.push_back(std::isfinite(x) ? json(x) : json(nullptr));
    }
    lambda.push_back(row);
  }
  samples["constraint_force"] = lambda;
}

}  // namespace cosmos
