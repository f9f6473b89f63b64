// Building a world: validation of every object in one pass, creation in scene order, the state
// layout, Prepare and the plan of controller waves.
#include <cmath>
#include <set>

#include "world_impl.h"

namespace choreo::core {

// ---- validation and creation ----

sdk::Status World::Impl::Validate(std::vector<std::string>& report) {
  std::set<std::string> names;
  size_t count = 0;
  for (Entry& e : entries) {
    std::vector<std::string> problems;
    if (!ValidObjectName(e.name)) {
      problems.push_back("object name '" + e.name +
                         "' is not allowed: use letters, digits, '_', '-' and '.'");
    }
    if (!names.insert(e.name).second) {
      problems.push_back("object name '" + e.name + "' is used twice; names must be unique");
    }
    auto found = registry->Find(e.type_id);
    if (!found.ok()) {
      problems.push_back(found.status().message());
    } else {
      e.info = found.value();
      const ChoreoFactory& f = *e.info->factory;
      if (f.kind == CHOREO_KIND_INTEGRATOR || f.kind == CHOREO_KIND_RENDERER ||
          f.kind == CHOREO_KIND_MOTION_FILTER) {
        problems.push_back("'" + e.type_id + "' is a " + KindName(f.kind) +
                           ", which is not added to a world as an object" +
                           (f.kind == CHOREO_KIND_INTEGRATOR ? "; use world.use_integrator() or "
                                                               "add(..., integrator=...)"
                                                             : ""));
      }
      e.params = ValidateParams(f.params, f.param_count, e.raw, problems);
      // object references must name objects of the scene, of the expected kind
      for (uint32_t p = 0; p < f.param_count; ++p) {
        const ChoreoParamSpec& spec = f.params[p];
        if (spec.type != CHOREO_PARAM_OBJECT || !e.params.Has(spec.name)) continue;
        sdk::ObjectRef ref = e.params.Object(spec.name);
        if (ref.name.empty() && ref.index == sdk::ObjectRef::kUnresolved) continue;  // optional
        auto idx = ResolveRef(ref);
        if (!idx.ok()) {
          problems.push_back("parameter '" + std::string(spec.name) +
                             "': " + idx.status().message());
          continue;
        }
        ref.index = idx.value();
        ref.generation = entries[idx.value()].generation;
        ref.name = entries[idx.value()].name;
        e.params.Set(spec.name, ref);
        const Entry& target = entries[idx.value()];
        auto tf = registry->Find(target.type_id);
        if (spec.choices && *spec.choices && tf.ok() &&
            std::string(KindName(tf.value()->factory->kind)) != spec.choices) {
          problems.push_back("parameter '" + std::string(spec.name) + "' = '" + target.name +
                             "' refers to " + Article(KindName(tf.value()->factory->kind)) +
                             ", expected " + Article(spec.choices));
        }
      }
      if (f.kind == CHOREO_KIND_SIMULATOR) {
        // the integrator of this simulator, validated like any object
        const std::string id = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
        auto integ = registry->Find(id);
        if (!integ.ok()) {
          problems.push_back("integrator: " + integ.status().message());
        } else if (integ.value()->factory->kind != CHOREO_KIND_INTEGRATOR) {
          problems.push_back("integrator '" + id + "' is a " +
                             KindName(integ.value()->factory->kind) + ", not an integrator");
        } else {
          const auto& raw = e.integrator_id.empty() ? settings.integrator_params : e.integrator_raw;
          std::vector<std::string> ip;
          (void)ValidateParams(integ.value()->factory->params, integ.value()->factory->param_count,
                               raw, ip);
          for (const std::string& m : ip) problems.push_back("integrator '" + id + "': " + m);
        }
      }
    }
    count += problems.size();
    if (!problems.empty()) {
      std::string block = e.where.Prefix() + "object " + e.Describe() + ":";
      for (const std::string& p : problems) {
        std::string indented = p;
        for (size_t at = 0; (at = indented.find('\n', at)) != std::string::npos; at += 3) {
          indented.insert(at + 1, "  ");
        }
        block += "\n  " + indented;
      }
      report.push_back(block);
    }
  }
  if (report.empty()) return sdk::Status::Ok();
  std::string msg;
  for (const std::string& r : report) msg += r + "\n";
  msg += std::to_string(count) + (count == 1 ? " problem" : " problems") +
         " in the scene; no object was created";
  return sdk::Status::Error(msg);
}

sdk::Status World::Impl::CreateObjects() {
  for (uint32_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    e.host = std::make_unique<ObjectHost>(this, geometry.get(), i);
    ChoreoCreateArgs args{sizeof(ChoreoCreateArgs), &e.params,
                          static_cast<sdk::Host*>(e.host.get()), e.name.c_str()};
    ChoreoStatus status{};
    void* made = nullptr;
    sdk::Status called = Guarded("object " + e.Describe(), "create",
                                 [&] { made = e.info->factory->create(&args, &status); });
    if (!called.ok()) return sdk::Status::Error(e.where.Prefix() + called.message());
    if (!made || status.code != 0) {
      if (made) e.info->factory->destroy(made);
      return sdk::Status::Error(e.where.Prefix() + "object " + e.Describe() +
                                ": create failed: " + status.message);
    }
    e.owned = {static_cast<sdk::Object*>(made), e.info->factory};
    if (e.kind() == CHOREO_KIND_SIMULATOR && !e.simulator()->SelfIntegrating()) {
      const std::string id = e.integrator_id.empty() ? settings.integrator : e.integrator_id;
      const FactoryInfo* integ = registry->Find(id).value();
      const auto& raw = e.integrator_id.empty() ? settings.integrator_params : e.integrator_raw;
      std::vector<std::string> unused;
      sdk::Params ip =
          ValidateParams(integ->factory->params, integ->factory->param_count, raw, unused);
      ChoreoCreateArgs iargs{sizeof(ChoreoCreateArgs), &ip, static_cast<sdk::Host*>(e.host.get()),
                             e.name.c_str()};
      void* im = nullptr;
      called = Guarded("integrator '" + id + "' for " + e.Describe(), "create",
                       [&] { im = integ->factory->create(&iargs, &status); });
      if (!called.ok()) return sdk::Status::Error(e.where.Prefix() + called.message());
      if (!im || status.code != 0) {
        return sdk::Status::Error(e.where.Prefix() + "integrator '" + id + "' for " + e.Describe() +
                                  ": create failed: " + status.message);
      }
      e.integrator = {static_cast<sdk::Object*>(im), integ->factory};
    }
  }
  return sdk::Status::Ok();
}

void World::Impl::Layout() {
  size_t nq = 0, nv = 0, na = 0, nc = 0;
  simulators.clear();
  controllers.clear();
  environments.clear();
  for (uint32_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    e.layout = e.owned.object->Layout();
    if (e.kind() != CHOREO_KIND_SIMULATOR) {
      e.layout.nq = 0;
      e.layout.nv = 0;
    }
    e.q_off = nq;
    e.v_off = nv;
    e.aux_off = na;
    nq += e.layout.nq;
    nv += e.layout.nv;
    na += e.layout.naux;
    e.cmd_off = nc;
    e.ncmd = 0;
    e.slots.clear();
    e.slot_offsets.clear();
    if (e.kind() == CHOREO_KIND_SIMULATOR) {
      e.slots = e.simulator()->CommandSlots();
      for (const sdk::CommandSlot& s : e.slots) {
        e.slot_offsets.push_back(e.ncmd);
        e.ncmd += static_cast<size_t>(s.size);
      }
      e.slot_writers.assign(e.slots.size(), "");
      nc += e.ncmd;
      simulators.push_back(i);
    } else if (e.kind() == CHOREO_KIND_CONTROLLER) {
      controllers.push_back(i);
    } else if (e.kind() == CHOREO_KIND_ENVIRONMENT) {
      environments.push_back(i);
    }
  }
  q.assign(nq, 0.0);
  v.assign(nv, 0.0);
  aux.assign(na, 0.0);
  cmd.assign(nc, 0.0);
  for (Entry& e : entries) {
    e.owned.object->InitState(View(e));
    for (size_t s = 0; s < e.slots.size(); ++s) {
      std::fill_n(cmd.begin() + static_cast<long>(e.cmd_off + e.slot_offsets[s]), e.slots[s].size,
                  e.slots[s].initial);
    }
  }
}

sdk::Result<std::unique_ptr<World>> World::Create(WorldSettings settings,
                                                  PluginRegistry* registry) {
  const std::string where = settings.where.Prefix() + "World: ";
  if (!(settings.dt > 0.0) || !std::isfinite(settings.dt) || settings.dt > 10.0) {
    return sdk::Status::Error(where + "dt = " + sdk::FormatValue(settings.dt) +
                              " s is not allowed: the time step must be in (0, 10] s");
  }
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(settings.gravity[k])) {
      return sdk::Status::Error(where + "gravity = " + sdk::FormatValue(settings.gravity) +
                                " must be finite");
    }
  }
  if (settings.threads < 1 || settings.threads > 256) {
    return sdk::Status::Error(where + "threads = " + std::to_string(settings.threads) +
                              " is out of range [1, 256]");
  }
  std::unique_ptr<World> w(new World());
  w->impl_->settings = std::move(settings);
  w->impl_->registry = registry ? registry : &PluginRegistry::Global();
  w->impl_->pool = std::make_unique<ThreadPool>(w->impl_->settings.threads);
  if (w->impl_->settings.ground) {
    // the default ground comes first, so it exists for every object's create
    auto ground = w->Add(kGroundId, "ground", {}, w->impl_->settings.where);
    if (!ground.ok()) return ground.status();
  }
  return w;
}

sdk::Result<ObjectHandle> World::Add(const std::string& type_id, const std::string& name,
                                     std::map<std::string, sdk::Value> params, SourceLocation where,
                                     const std::string& integrator,
                                     std::map<std::string, sdk::Value> integrator_params) {
  if (impl_->prepared) {
    return sdk::Status::Error(where.Prefix() + "cannot add '" + type_id +
                              "': the world has started; add every object before the first step");
  }
  Entry e;
  e.type_id = type_id;
  e.raw = std::move(params);
  e.where = std::move(where);
  e.integrator_id = integrator;
  e.integrator_raw = std::move(integrator_params);
  e.generation = impl_->generation;
  if (name.empty()) {
    // "choreo.particles.spring_chain" → "spring_chain", then "spring_chain_2", ...
    std::string base = type_id.substr(type_id.rfind('.') + 1);
    std::string candidate = base;
    for (int n = 2;; ++n) {
      bool taken = false;
      for (const Entry& other : impl_->entries) taken = taken || other.name == candidate;
      if (!taken) break;
      candidate = base + "_" + std::to_string(n);
    }
    e.name = candidate;
  } else {
    e.name = name;
  }
  impl_->entries.push_back(std::move(e));
  return ObjectHandle{static_cast<uint32_t>(impl_->entries.size() - 1), impl_->generation};
}

sdk::Status World::UseIntegrator(const std::string& type_id,
                                 std::map<std::string, sdk::Value> params, SourceLocation where) {
  if (impl_->prepared) {
    return sdk::Status::Error(where.Prefix() +
                              "cannot change the integrator after the world started");
  }
  impl_->settings.integrator = type_id;
  impl_->settings.integrator_params = std::move(params);
  return sdk::Status::Ok();
}

bool World::prepared() const { return impl_->prepared; }

sdk::Status World::Prepare() {
  Impl& w = *impl_;
  if (w.prepared) return sdk::Status::Ok();
  std::vector<std::string> report;
  sdk::Status ok = w.Validate(report);
  if (!ok.ok()) {
    if (w.settings.ground && !w.registry->Find(kGroundId).ok()) {
      return sdk::Status::Error(ok.message() +
                                "\nhint: the default ground plugin was not found; load it or "
                                "create the world with ground=None");
    }
    return ok;
  }
  ok = w.CreateObjects();
  if (ok.ok()) {
    ok = Guarded("the scene", "Layout/InitState", [&] {
      w.Layout();
      return sdk::Status::Ok();
    });
  }
  if (ok.ok()) {
    for (uint32_t i = 0; i < w.entries.size() && ok.ok(); ++i) {
      Entry& e = w.entries[i];
      w.preparing = i;
      sdk::Status s = sdk::Status::Ok();
      sdk::Status called =
          Guarded("object " + e.Describe(), "Prepare", [&] { s = e.owned.object->Prepare(w); });
      if (!called.ok()) {
        ok = sdk::Status::Error(e.where.Prefix() + called.message());
      } else if (!s.ok()) {
        ok = sdk::Status::Error(e.where.Prefix() + "object " + e.Describe() + ": " + s.message());
      }
    }
  }
  if (ok.ok()) {
    // the common interface first, then what the object adds
    for (Entry& e : w.entries) {
      e.iface = {};
      if (e.kind() == CHOREO_KIND_SIMULATOR) {
        sdk::Simulator* sim = e.simulator();
        e.iface.probes.push_back({"q", "Generalized coordinates (nq).",
                                  [](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    out.data.assign(s.q.begin(), s.q.end());
                                    out.shape = {static_cast<int64_t>(s.q.size())};
                                  },
                                  true});
        e.iface.probes.push_back({"qdot", "Generalized velocities (nv).",
                                  [](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    out.data.assign(s.v.begin(), s.v.end());
                                    out.shape = {static_cast<int64_t>(s.v.size())};
                                  },
                                  true});
        e.iface.probes.push_back({"positions", "The points the body consists of (N×3, m).",
                                  [sim](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    std::vector<glm::dvec3> pts;
                                    sim->Positions(s, pts);
                                    out.data.resize(pts.size() * 3);
                                    for (size_t k = 0; k < pts.size(); ++k) {
                                      for (int c = 0; c < 3; ++c) out.data[3 * k + c] = pts[k][c];
                                    }
                                    out.shape = {static_cast<int64_t>(pts.size()), 3};
                                  },
                                  true});
        e.iface.probes.push_back({"center_of_mass", "Mass-weighted mean position (3, m).",
                                  [sim](sdk::ConstStateView s, sdk::ProbeValue& out) {
                                    glm::dvec3 c = sim->CenterOfMass(s);
                                    out.data = {c.x, c.y, c.z};
                                    out.shape = {3};
                                  },
                                  true});
        e.iface.actions.push_back(
            {"set_q", "Sets all nq coordinates.", [](sdk::StateView s, std::span<const double> a) {
               if (a.size() != s.q.size()) {
                 return sdk::Status::Error("set_q expects " + std::to_string(s.q.size()) +
                                           " values, got " + std::to_string(a.size()));
               }
               std::copy(a.begin(), a.end(), s.q.begin());
               return sdk::Status::Ok();
             }});
        e.iface.actions.push_back({"set_qdot", "Sets all nv velocities.",
                                   [](sdk::StateView s, std::span<const double> a) {
                                     if (a.size() != s.v.size()) {
                                       return sdk::Status::Error(
                                           "set_qdot expects " + std::to_string(s.v.size()) +
                                           " values, got " + std::to_string(a.size()));
                                     }
                                     std::copy(a.begin(), a.end(), s.v.begin());
                                     return sdk::Status::Ok();
                                   }});
      }
      ok = Guarded("object " + e.Describe(), "DescribeInterface", [&] {
        e.owned.object->DescribeInterface(e.iface);
        return sdk::Status::Ok();
      });
      if (!ok.ok()) break;
    }
  }
  if (!ok.ok()) {
    w.DestroyAll();
    return ok;
  }
  w.step_errors.assign(w.entries.size(), "");
  w.step_reports.assign(w.entries.size(), {});
  w.run_reports.assign(w.entries.size(), {});
  size_t largest = 0;
  for (uint32_t i = 0; i < w.entries.size(); ++i) {
    w.entries[i].access = std::make_unique<ObjectAccess>(&w, i);
    const sdk::StateLayout& l = w.entries[i].layout;
    largest = std::max<size_t>(largest, std::max({l.nq, l.nv, l.naux}));
  }
  w.zeros.assign(largest, 0.0);
  w.PlanControllerWaves();
  w.prepared = true;
  return sdk::Status::Ok();
}

void World::Impl::PlanControllerWaves() {
  // a controller conflicts with an earlier one when they bind slots of the same simulator or
  // either declared a read of the other; it goes one wave after the last it conflicts with, so
  // the waves give the result of running every controller in scene order
  controller_waves.clear();
  std::vector<size_t> wave_of(entries.size(), 0);
  auto conflict = [&](const Entry& a, uint32_t ai, const Entry& b, uint32_t bi) {
    for (uint32_t s : a.bound_simulators) {
      if (std::find(b.bound_simulators.begin(), b.bound_simulators.end(), s) !=
          b.bound_simulators.end()) {
        return true;
      }
    }
    auto reads = [](const Entry& x, uint32_t i) {
      return std::find(x.declared_reads.begin(), x.declared_reads.end(), i) !=
             x.declared_reads.end();
    };
    return reads(a, bi) || reads(b, ai);
  };
  for (size_t k = 0; k < controllers.size(); ++k) {
    const uint32_t c = controllers[k];
    size_t wave = 0;
    for (size_t j = 0; j < k; ++j) {
      const uint32_t p = controllers[j];
      if (conflict(entries[c], c, entries[p], p)) wave = std::max(wave, wave_of[p] + 1);
    }
    wave_of[c] = wave;
    if (controller_waves.size() <= wave) controller_waves.resize(wave + 1);
    controller_waves[wave].push_back(c);
  }
}

}  // namespace choreo::core
