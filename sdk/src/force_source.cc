// Forces at a hypothetical state (force_source.h).
#include "choreo/sdk/force_source.h"

#include <string>
#include <vector>

#include "choreo/sdk/assert.h"
#include "choreo/sdk/kinematics.h"

namespace choreo::sdk {

ForceSourceAbility::~ForceSourceAbility() = default;

void StaticLoads(const CharacterModel& model, const double* q, const Eigen::Vector3d& gravity,
                 std::span<const ExternalForce<double>> forces, Kinematics<double>& kin,
                 double* out) {
  ForwardKinematics<double>(model, q, kin);
  // per body: the wrench [moment about the world origin; force] on it and its subtree
  thread_local std::vector<Eigen::Vector3d> moment, force;
  const size_t nb = model.bodies.size();
  moment.assign(nb, Eigen::Vector3d::Zero());
  force.assign(nb, Eigen::Vector3d::Zero());
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    const Eigen::Vector3d c = kin.body[b].p + kin.body[b].R * body.com;
    const Eigen::Vector3d w = body.mass * gravity;
    moment[b] = c.cross(w);
    force[b] = w;
  }
  for (const ExternalForce<double>& f : forces) {
    CHOREO_ASSERT(f.body >= 0 && static_cast<size_t>(f.body) < nb,
                  "StaticLoads: an external force names a body the character lacks");
    moment[static_cast<size_t>(f.body)] += f.point.cross(f.force) + f.torque;
    force[static_cast<size_t>(f.body)] += f.force;
  }
  for (size_t b = nb; b-- > 0;) {
    const int parent = model.bodies[b].parent;
    if (parent < 0) continue;
    moment[static_cast<size_t>(parent)] += moment[b];
    force[static_cast<size_t>(parent)] += force[b];
  }
  for (int i = 0; i < model.nv; ++i) {
    const size_t k = static_cast<size_t>(i), b = static_cast<size_t>(kin.velocity_body[k]);
    const Eigen::Vector3d& a = kin.axis[k];
    // S_i = [a; p × a] for a turn about a through the body origin p, [0; a] for a slide
    out[i] = kin.rotational[k] ? a.dot(moment[b] - kin.body[b].p.cross(force[b])) : a.dot(force[b]);
  }
}

void AddGeneralizedForce(const CharacterModel& model, const double* q,
                         std::span<const ExternalForce<double>> forces,
                         DynamicsWorkspace<double>& ws, double* out) {
  if (forces.empty()) return;
  thread_local std::vector<double> tau;
  tau.resize(static_cast<size_t>(model.nv));
  StaticLoads(model, q, Eigen::Vector3d::Zero(), forces, ws.kin, tau.data());
  for (int i = 0; i < model.nv; ++i) out[i] += tau[static_cast<size_t>(i)];
}

void AddContactForceProbes(ContactForcesFn forces, std::string_view how, Interface& out) {
  out.probes.push_back(
      {"contact_forces",
       "The ground's force on each contact point (contacts × 3, world N) at the state, " +
           std::string(how) + ".",
       [forces](ConstStateView s, ProbeValue& v) {
         std::vector<ExternalForce<double>> f;
         forces(s, f);
         v.data.clear();
         for (const auto& e : f) v.data.insert(v.data.end(), e.force.data(), e.force.data() + 3);
         v.shape = {static_cast<int64_t>(f.size()), 3};
       },
       true});
  out.probes.push_back({"contact_force_total",
                        "The sum of 'contact_forces' (3, world N): m g up when standing still.",
                        [forces](ConstStateView s, ProbeValue& v) {
                          std::vector<ExternalForce<double>> f;
                          forces(s, f);
                          Eigen::Vector3d total = Eigen::Vector3d::Zero();
                          for (const auto& e : f) total += e.force;
                          v.data.assign(total.data(), total.data() + 3);
                          v.shape = {3};
                        },
                        true});
}

}  // namespace choreo::sdk
