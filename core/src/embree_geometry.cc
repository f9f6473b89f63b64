// Embree-backed candidate selection for the geometry service (see embree_geometry.h).
#include "embree_geometry.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "shape_queries.h"

namespace choreo::core {

namespace {

constexpr unsigned kNone = RTC_INVALID_GEOMETRY_ID;

float PadDown(double x, double pad) { return std::nextafter(static_cast<float>(x - pad), -INFINITY); }
float PadUp(double x, double pad) { return std::nextafter(static_cast<float>(x + pad), INFINITY); }

// what Embree hands back to the callbacks: the store and the slot (never a pointer into the
// slot vector, which moves when it grows)
struct UserData {
  const ShapeStore* store;
  uint32_t slot;
  const sdk::Shape& shape() const { return store->shape_at(slot); }
};

void BoundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* data = static_cast<const UserData*>(args->geometryUserPtr);
  glm::dvec3 lo, hi;
  shapes::Bounds(data->shape(), static_cast<int>(args->primID), lo, hi);
  const double scale = std::max({glm::length(lo), glm::length(hi), glm::length(hi - lo)});
  const double pad = EmbreeGeometry::kPadRelative * scale + 1e-7;
  args->bounds_o->lower_x = PadDown(lo.x, pad);
  args->bounds_o->lower_y = PadDown(lo.y, pad);
  args->bounds_o->lower_z = PadDown(lo.z, pad);
  args->bounds_o->upper_x = PadUp(hi.x, pad);
  args->bounds_o->upper_y = PadUp(hi.y, pad);
  args->bounds_o->upper_z = PadUp(hi.z, pad);
}

// the exact ray and the best hit so far travel with the Embree context
struct RayContext {
  RTCIntersectContext embree;  // first member: Embree hands back a pointer to it
  glm::dvec3 origin, dir;
  double best_t;
  int best_prim = -1;
  uint32_t best_slot = 0xffffffffu;
  glm::dvec3 best_normal{0.0};
};

void IntersectCallback(const RTCIntersectFunctionNArguments* args) {
  if (!args->valid[0]) return;
  auto* ctx = reinterpret_cast<RayContext*>(args->context);
  const auto* data = static_cast<const UserData*>(args->geometryUserPtr);
  auto hit = shapes::Ray(data->shape(), static_cast<int>(args->primID), ctx->origin, ctx->dir, ctx->best_t);
  if (!hit || hit->t >= ctx->best_t) return;
  ctx->best_t = hit->t;
  ctx->best_prim = static_cast<int>(args->primID);
  ctx->best_slot = data->slot;
  ctx->best_normal = hit->normal;
  // let Embree cull what is surely farther, keeping float-near candidates for the exact test
  auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
  rh->ray.tfar = PadUp(hit->t, EmbreeGeometry::kPadRelative * hit->t + 1e-7);
  rh->hit.geomID = args->geomID;
  rh->hit.primID = args->primID;
}

// the slot behind an Embree geometry id, for the point-query callbacks
const UserData* DataOf(RTCScene scene, unsigned geom_id) {
  return static_cast<const UserData*>(rtcGetGeometryUserData(rtcGetGeometry(scene, geom_id)));
}

// a float point query around `p` whose radius covers every shape the exact radius does
RTCPointQuery PaddedQuery(const glm::dvec3& p, double radius) {
  RTCPointQuery q;
  q.x = static_cast<float>(p.x);
  q.y = static_cast<float>(p.y);
  q.z = static_cast<float>(p.z);
  q.time = 0.0f;
  q.radius = PadUp(radius, EmbreeGeometry::kPadRelative * (glm::length(p) + radius) + 1e-7);
  return q;
}

}  // namespace

struct EmbreeGeometry::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<unsigned> geometry_of_slot;  // Embree geometry id per slot, kNone when absent
  std::vector<std::unique_ptr<UserData>> user_data;
  std::vector<uint32_t> planes;           // slots holding planes
  std::vector<uint32_t> generations;      // per slot, for handles built inside callbacks
  mutable std::atomic<bool> dirty{false};
};

EmbreeGeometry::EmbreeGeometry() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw std::runtime_error("Embree: rtcNewDevice failed");
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_DYNAMIC | RTC_SCENE_FLAG_ROBUST);
  rtcCommitScene(impl_->scene);
}

EmbreeGeometry::~EmbreeGeometry() {
  rtcReleaseScene(impl_->scene);
  rtcReleaseDevice(impl_->device);
}

void EmbreeGeometry::OnChanged(uint32_t index) {
  Impl& m = *impl_;
  if (m.geometry_of_slot.size() <= index) {
    m.geometry_of_slot.resize(index + 1, kNone);
    m.user_data.resize(index + 1);
    m.generations.resize(index + 1, 0);
  }
  m.generations[index] = slots_[index].generation;
  // drop whatever this slot had, then register what it holds now
  if (m.geometry_of_slot[index] != kNone) {
    rtcDetachGeometry(m.scene, m.geometry_of_slot[index]);
    m.geometry_of_slot[index] = kNone;
  }
  std::erase(m.planes, index);
  const Slot& slot = slots_[index];
  if (slot.used) {
    if (slot.shape.type == sdk::ShapeType::kPlane) {
      m.planes.push_back(index);
    } else {
      m.user_data[index] = std::make_unique<UserData>(UserData{this, index});
      RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
      rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(shapes::PrimitiveCount(slot.shape)));
      rtcSetGeometryUserData(g, m.user_data[index].get());
      rtcSetGeometryBoundsFunction(g, &BoundsCallback, nullptr);
      rtcSetGeometryIntersectFunction(g, &IntersectCallback);
      rtcCommitGeometry(g);
      m.geometry_of_slot[index] = rtcAttachGeometry(m.scene, g);
      rtcReleaseGeometry(g);
    }
  }
  m.dirty = true;
}

// the scene is rebuilt once after a batch of edits, by the first query that needs it
void EmbreeGeometry::CommitIfDirty() const {
  if (!impl_->dirty.load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(commit_mutex_);
  if (!impl_->dirty.load(std::memory_order_relaxed)) return;
  rtcCommitScene(impl_->scene);
  impl_->dirty.store(false, std::memory_order_release);
}

std::optional<sdk::RayHit> EmbreeGeometry::RayCast(const glm::dvec3& origin,
                                                   const glm::dvec3& direction,
                                                   double max_distance) const {
  const double len = glm::length(direction);
  if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
  CommitIfDirty();
  RayContext ctx;
  rtcInitIntersectContext(&ctx.embree);
  ctx.origin = origin;
  ctx.dir = direction / len;
  ctx.best_t = max_distance;
  // the unbounded planes first, exactly
  for (uint32_t i : impl_->planes) {
    auto hit = shapes::Ray(slots_[i].shape, 0, origin, ctx.dir, ctx.best_t);
    if (hit && hit->t < ctx.best_t) {
      ctx.best_t = hit->t;
      ctx.best_slot = i;
      ctx.best_prim = 0;
      ctx.best_normal = hit->normal;
    }
  }
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x);
  rh.ray.org_y = static_cast<float>(origin.y);
  rh.ray.org_z = static_cast<float>(origin.z);
  rh.ray.dir_x = static_cast<float>(ctx.dir.x);
  rh.ray.dir_y = static_cast<float>(ctx.dir.y);
  rh.ray.dir_z = static_cast<float>(ctx.dir.z);
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::isfinite(ctx.best_t) ? PadUp(ctx.best_t, kPadRelative * ctx.best_t + 1e-7)
                                          : std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xffffffffu;
  rh.ray.flags = 0;
  rh.hit.geomID = kNone;
  rtcIntersect1(impl_->scene, &ctx.embree, &rh);
  if (ctx.best_slot == 0xffffffffu) return std::nullopt;
  const sdk::Shape& s = slots_[ctx.best_slot].shape;
  return sdk::RayHit{{ctx.best_slot, slots_[ctx.best_slot].generation},
                     s.type == sdk::ShapeType::kMesh ? ctx.best_prim : -1, ctx.best_t,
                     origin + ctx.best_t * ctx.dir, ctx.best_normal};
}

std::optional<sdk::ClosestPoint> EmbreeGeometry::Closest(const glm::dvec3& point,
                                                         double radius) const {
  CommitIfDirty();
  std::optional<sdk::ClosestPoint> best;
  auto offer = [&](uint32_t slot, int prim) {
    sdk::ClosestPoint c = shapes::Closest(slots_[slot].shape, prim, point);
    if (std::fabs(c.distance) <= radius && (!best || std::fabs(c.distance) < std::fabs(best->distance))) {
      c.shape = {slot, slots_[slot].generation};
      best = c;
    }
  };
  for (uint32_t i : impl_->planes) offer(i, 0);
  struct Ctx {
    const EmbreeGeometry* self;
    decltype(offer)* offer_fn;
    const std::optional<sdk::ClosestPoint>* best;
  } ctx{this, &offer, &best};
  RTCPointQuery q = PaddedQuery(point, radius);
  RTCPointQueryContext pctx;
  rtcInitPointQueryContext(&pctx);
  rtcPointQuery(impl_->scene, &q, &pctx,
                [](RTCPointQueryFunctionArguments* args) -> bool {
                  auto* c = static_cast<Ctx*>(args->userPtr);
                  const UserData* data = DataOf(c->self->impl_->scene, args->geomID);
                  (*c->offer_fn)(data->slot, static_cast<int>(args->primID));
                  if (!*c->best) return false;
                  // shrink the search to the best exact distance so far (padded)
                  const double d = std::fabs((*c->best)->distance);
                  const float shrunk = PadUp(d, kPadRelative * (d + 1.0) + 1e-7);
                  if (shrunk < args->query->radius) {
                    args->query->radius = shrunk;
                    return true;
                  }
                  return false;
                },
                &ctx);
  return best;
}

void EmbreeGeometry::OverlapSphere(
    const glm::dvec3& centre, double radius,
    const std::function<void(sdk::ShapeId, const sdk::Shape&)>& fn) const {
  CommitIfDirty();
  std::vector<uint32_t> hits;
  for (uint32_t i : impl_->planes) {
    if (shapes::Closest(slots_[i].shape, 0, centre).distance <= radius) hits.push_back(i);
  }
  struct Ctx {
    const EmbreeGeometry* self;
    glm::dvec3 centre;
    double radius;
    std::vector<uint32_t>* hits;
  } ctx{this, centre, radius, &hits};
  RTCPointQuery q = PaddedQuery(centre, radius);
  RTCPointQueryContext pctx;
  rtcInitPointQueryContext(&pctx);
  rtcPointQuery(impl_->scene, &q, &pctx,
                [](RTCPointQueryFunctionArguments* args) -> bool {
                  auto* c = static_cast<Ctx*>(args->userPtr);
                  const UserData* data = DataOf(c->self->impl_->scene, args->geomID);
                  if (shapes::Closest(data->shape(), static_cast<int>(args->primID), c->centre).distance <=
                      c->radius) {
                    c->hits->push_back(data->slot);
                  }
                  return false;
                },
                &ctx);
  // each shape once, in slot order, whatever order the BVH visited them in
  std::sort(hits.begin(), hits.end());
  hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
  for (uint32_t i : hits) fn({i, slots_[i].generation}, slots_[i].shape);
}

}  // namespace choreo::core
