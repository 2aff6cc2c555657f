#include "sim/reduced_stepping.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <unistd.h>

#include "io/atomic_file.h"

namespace mearm::sim {

namespace {

struct Span {
  std::size_t begin = std::string::npos, end = std::string::npos;
};

bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// The end (one past '>') of the tag opening at `lt`, and whether it closes itself.
std::size_t TagEnd(const std::string& x, std::size_t lt, bool* self_closing) {
  const std::size_t gt = x.find('>', lt);
  if (gt == std::string::npos) return gt;
  *self_closing = gt > lt && x[gt - 1] == '/';
  return gt + 1;
}

// The <body> element whose name attribute is `name`, nested bodies included.
Span BodyElement(const std::string& x, const std::string& name) {
  const std::string attr = "name=\"" + name + "\"";
  for (std::size_t at = x.find(attr); at != std::string::npos; at = x.find(attr, at + 1)) {
    if (at == 0 || !IsSpace(x[at - 1])) continue;
    const std::size_t lt = x.rfind('<', at);
    if (lt == std::string::npos || x.compare(lt, 5, "<body") != 0 || !IsSpace(x[lt + 5])) continue;
    if (x.find('>', lt) < at) continue;
    bool self_closing = false;
    std::size_t p = TagEnd(x, lt, &self_closing);
    if (p == std::string::npos) return {};
    for (int depth = self_closing ? 0 : 1; depth > 0;) {
      const std::size_t open = x.find("<body", p), close = x.find("</body>", p);
      if (close == std::string::npos) return {};
      if (open < close && (IsSpace(x[open + 5]) || x[open + 5] == '>')) {
        p = TagEnd(x, open, &self_closing);
        depth += self_closing ? 0 : 1;
      } else if (open < close) {
        p = open + 5;
      } else {
        p = close + 7;
        --depth;
      }
    }
    return {lt, p};
  }
  return {};
}

// The object's element as proxy `i`: every name in it made the proxy's own.
std::string ProxyElement(const std::string& object_xml, int i) {
  const std::string suffix = "_mearm_proxy" + std::to_string(i);
  std::string out = object_xml;
  const std::string key = "name=\"";
  for (std::size_t at = out.find(key); at != std::string::npos; at = out.find(key, at + 1)) {
    if (at > 0 && !IsSpace(out[at - 1])) continue;
    const std::size_t end = out.find('"', at + key.size());
    if (end == std::string::npos) break;
    out.insert(end, suffix);
  }
  return out;
}

// The element without its <joint …/> and <freejoint …/> children.
std::string WithoutJoints(std::string x) {
  for (const std::string tag : {"<joint", "<freejoint"}) {
    for (std::size_t at = x.find(tag); at != std::string::npos; at = x.find(tag, at)) {
      const std::size_t end = x.find("/>", at);
      if (end == std::string::npos) return "";
      x.erase(at, end + 2 - at);
    }
  }
  return x;
}

int JointQposSize(int type) { return type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1; }
int JointDofSize(int type) { return type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1; }

bool SameName(const mjModel* a, const mjModel* b, mjtObj type, int ia, int ib) {
  const char* na = mj_id2name(a, type, ia);
  const char* nb = mj_id2name(b, type, ib);
  return (!na && !nb) || (na && nb && std::strcmp(na, nb) == 0);
}

template <class T>
bool Same(const T* a, const T* b, int ia, int ib, int n) {
  return std::equal(a + n * ia, a + n * ia + n, b + n * ib);
}

template <class T>
void CopyRow(const T* from, T* to, int f, int r, int n) {
  std::copy(from + n * f, from + n * f + n, to + n * r);
}

// A geom's shape, place on its body and contact parameters.
void CopyGeomContact(const mjModel* from, int g, mjModel* to, int h) {
  CopyRow(from->geom_size, to->geom_size, g, h, 3);
  CopyRow(from->geom_pos, to->geom_pos, g, h, 3);
  CopyRow(from->geom_quat, to->geom_quat, g, h, 4);
  CopyRow(from->geom_friction, to->geom_friction, g, h, 3);
  CopyRow(from->geom_solref, to->geom_solref, g, h, mjNREF);
  CopyRow(from->geom_solimp, to->geom_solimp, g, h, mjNIMP);
  to->geom_rbound[h] = from->geom_rbound[g];
  to->geom_solmix[h] = from->geom_solmix[g];
  to->geom_margin[h] = from->geom_margin[g];
  to->geom_gap[h] = from->geom_gap[g];
  to->geom_condim[h] = from->geom_condim[g];
  to->geom_priority[h] = from->geom_priority[g];
  to->geom_contype[h] = from->geom_contype[g];
  to->geom_conaffinity[h] = from->geom_conaffinity[g];
}

// Reduced models compiled before in this process: a campaign's trials of one
// scene compile each once (about 15 ms; a copy takes 0.02 ms). Bounded; the
// map lives as long as the process.
mjModel* CompileCached(const std::string& xml) {
  static std::mutex mutex;
  static auto* cache = new std::map<std::string, mjModel*>();
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache->find(xml);
  if (it == cache->end()) {
    std::string error;
    mjModel* m = nullptr;
    try {
      m = CompileMjcfText(xml, &error);
    } catch (...) {
      m = nullptr;
    }
    if (m && !error.empty()) mj_deleteModel(m), m = nullptr;
    if (cache->size() >= 64) {
      for (auto& entry : *cache) {
        if (entry.second) mj_deleteModel(entry.second);
      }
      cache->clear();
    }
    it = cache->emplace(xml, m).first;
  }
  return it->second ? mj_copyModel(nullptr, it->second) : nullptr;
}

}  // namespace

std::string AbsoluteFilePaths(const std::string& xml, const std::string& dir) {
  std::string out = xml;
  const std::string key = "file=\"";
  for (std::size_t at = out.find(key); at != std::string::npos; at = out.find(key, at + 1)) {
    if (at > 0 && !IsSpace(out[at - 1])) continue;
    const std::size_t start = at + key.size(), end = out.find('"', start);
    if (end == std::string::npos) break;
    const std::string path = out.substr(start, end - start);
    if (path.empty() || path[0] == '/') continue;
    out.replace(start, end - start, (std::filesystem::path(dir) / path).lexically_normal().string());
  }
  return out;
}

mjModel* CompileMjcfText(const std::string& xml, std::string* error) {
  char dir_template[] = "/tmp/mearm_scene_XXXXXX";
  if (!mkdtemp(dir_template)) {
    throw io::WriteError(std::string("/tmp: cannot create a temporary folder for the scene: ") + std::strerror(errno));
  }
  const std::string dir = dir_template, path = dir + "/scene.xml";
  // MuJoCo 2.2.2 resolves includes against the model's folder, even absolute
  // ones: rewrite them relative to the temporary folder.
  std::string text = xml;
  const std::string key = "file=\"/";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t start = at + key.size() - 1, end = text.find('"', start);
    if (end == std::string::npos) break;
    text.replace(start, end - start, std::filesystem::relative(text.substr(start, end - start), dir).string());
  }
  try {
    io::WriteFileAtomically(path, text);
  } catch (...) {
    std::filesystem::remove_all(dir);
    throw;
  }
  char buffer[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, buffer, sizeof buffer);
  std::filesystem::remove_all(dir);
  *error = buffer;
  return m;
}

// One reduced model: the scene without objects, k proxies at its end, and
// the maps between its indices and the full model's.
struct ReducedStepping::Reduced {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  bool ok = false;
  bool mapped = false;  // the maps below hold `assigned`
  int first_proxy_body = 0, first_static_body = 0, statics = 0;
  std::vector<int> assigned;  // the object body each proxy stands in for
  std::vector<int> assigned_static = std::vector<int>(1, -1);  // and each static proxy (none yet)
  // (full, reduced) index pairs: the scene's own, then the proxies'.
  std::vector<std::pair<int, int>> fixed_qpos, fixed_dof, fixed_body, fixed_geom;
  std::vector<std::pair<int, int>> qpos, dof, body, geom, site, cam, light;
  ~Reduced() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

ReducedStepping::ReducedStepping(std::string xml, const mjModel* full, std::vector<int> objects)
    : objects_(std::move(objects)) {
  reduced_.resize((kMaxProxies + 1) * std::size(kStaticSizes));
  std::vector<Span> spans;
  for (int b : objects_) {
    const char* name = mj_id2name(full, mjOBJ_BODY, b);
    const Span s = name ? BodyElement(xml, name) : Span{};
    if (s.begin == std::string::npos) return;  // not in the top file: no reduced stepping
    spans.push_back(s);
  }
  const std::size_t worldbody_end = xml.rfind("</worldbody>");
  if (spans.empty() || worldbody_end == std::string::npos) return;
  proxy_template_ = xml.substr(spans.front().begin, spans.front().end - spans.front().begin);
  static_template_ = WithoutJoints(proxy_template_);
  // Spans that overlap (a body element half inside a comment, say) mean the
  // text was not read as MuJoCo reads it: no reduced stepping.
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.begin > b.begin; });
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (spans[i].end > worldbody_end || (i > 0 && spans[i].end > spans[i - 1].begin)) return;
  }
  for (const Span& s : spans) xml.erase(s.begin, s.end - s.begin);
  if (xml.rfind("</worldbody>") == std::string::npos) return;
  stripped_xml_ = std::move(xml);
}

ReducedStepping::~ReducedStepping() = default;

ReducedStepping::Reduced* ReducedStepping::ModelFor(const mjModel* full, int k, int touchable) {
  if (stripped_xml_.empty()) return nullptr;
  std::size_t size = 0;
  while (kStaticSizes[size] < touchable) ++size;  // touchable <= kMaxStaticProxies
  std::unique_ptr<Reduced>& slot = reduced_[static_cast<std::size_t>(k) * std::size(kStaticSizes) + size];
  if (slot) return slot->ok ? slot.get() : nullptr;
  slot = std::make_unique<Reduced>();
  try {
    return Build(full, k, kStaticSizes[size], slot.get()) ? slot.get() : nullptr;
  } catch (const std::exception&) {
    slot->ok = false;  // a text this cannot read: the full model steps
    return nullptr;
  }
}

bool ReducedStepping::Build(const mjModel* full, int k, int statics, Reduced* built) {
  Reduced& r = *built;
  r.statics = statics;
  std::string xml = stripped_xml_, proxies;
  for (int i = 0; i < k; ++i) proxies += ProxyElement(proxy_template_, i) + "\n";
  for (int i = 0; i < statics; ++i) proxies += ProxyElement(static_template_, kMaxProxies + i) + "\n";
  xml.insert(xml.rfind("</worldbody>"), proxies);
  r.m = CompileCached(xml);
  if (!r.m) return false;
  const mjModel* m = r.m;
  const int nobj = static_cast<int>(objects_.size());
  if (m->nbody != full->nbody - nobj + k + statics || m->njnt != full->njnt - nobj + k || m->nu != full->nu ||
      m->na != full->na || m->ncam != full->ncam || m->nlight != full->nlight) {
    return false;
  }
  std::vector<int> body_of(full->nbody, -1);
  for (int b = 0, rb = 0; b < full->nbody; ++b) {
    if (std::find(objects_.begin(), objects_.end(), b) != objects_.end()) continue;
    if (!SameName(full, m, mjOBJ_BODY, b, rb) || !Same(full->body_pos, m->body_pos, b, rb, 3) ||
        !Same(full->body_quat, m->body_quat, b, rb, 4) || full->body_mass[b] != m->body_mass[rb]) {
      return false;
    }
    body_of[b] = rb;
    r.fixed_body.emplace_back(b, rb++);
  }
  r.first_proxy_body = full->nbody - nobj;
  r.first_static_body = r.first_proxy_body + k;
  for (int i = 0; i < statics; ++i) {
    const int b = r.first_static_body + i;
    if (m->body_jntnum[b] != 0 || m->body_weldid[b] != 0) return false;
  }
  for (int j = 0, rj = 0; j < full->njnt; ++j) {
    if (body_of[full->jnt_bodyid[j]] < 0) continue;
    const int type = full->jnt_type[j];
    if (m->jnt_type[rj] != type || m->jnt_bodyid[rj] != body_of[full->jnt_bodyid[j]]) return false;
    for (int q = 0; q < JointQposSize(type); ++q) r.fixed_qpos.emplace_back(full->jnt_qposadr[j] + q, m->jnt_qposadr[rj] + q);
    for (int v = 0; v < JointDofSize(type); ++v) r.fixed_dof.emplace_back(full->jnt_dofadr[j] + v, m->jnt_dofadr[rj] + v);
    ++rj;
  }
  for (int g = 0, rg = 0; g < full->ngeom; ++g) {
    if (body_of[full->geom_bodyid[g]] < 0) continue;
    if (rg >= m->ngeom || m->geom_type[rg] != full->geom_type[g] || m->geom_bodyid[rg] != body_of[full->geom_bodyid[g]] ||
        m->geom_dataid[rg] != full->geom_dataid[g] || !Same(full->geom_size, m->geom_size, g, rg, 3)) {
      return false;
    }
    r.fixed_geom.emplace_back(g, rg++);
  }
  for (int s = 0, rs = 0; s < full->nsite; ++s) {
    if (body_of[full->site_bodyid[s]] < 0) continue;
    if (rs >= m->nsite || m->site_bodyid[rs] != body_of[full->site_bodyid[s]]) return false;
    r.site.emplace_back(s, rs++);
  }
  for (int c = 0; c < full->ncam; ++c) {
    if (m->cam_bodyid[c] != body_of[full->cam_bodyid[c]]) return false;
    r.cam.emplace_back(c, c);
  }
  for (int l = 0; l < full->nlight; ++l) {
    if (m->light_bodyid[l] != body_of[full->light_bodyid[l]]) return false;
    r.light.emplace_back(l, l);
  }
  for (int u = 0; u < full->nu; ++u) {
    if (!SameName(full, m, mjOBJ_ACTUATOR, u, u)) return false;
  }
  // Room for what this model holds (the scene's is sized for all its
  // objects, and mj_makeData clears an njmax x njmax matrix: ~1 ms at 500).
  const int held = k + statics;
  r.m->nconmax = std::min(full->nconmax, 50 + 12 * held);
  r.m->njmax = std::min(full->njmax, 200 + 40 * held);
  r.d = mj_makeData(r.m);
  r.ok = r.d != nullptr;
  return r.ok;
}

// Proxies stand in for the awake objects, in their order: each takes its
// object's inertia and contact parameters (the scene's objects may differ).
bool ReducedStepping::Assign(const mjModel* full, Reduced* r, const std::vector<int>& awake) {
  mjModel* m = r->m;
  r->qpos = r->fixed_qpos, r->dof = r->fixed_dof, r->body = r->fixed_body, r->geom = r->fixed_geom;
  r->mapped = false;
  for (std::size_t i = 0; i < awake.size(); ++i) {
    const int ob = awake[i], pb = r->first_proxy_body + static_cast<int>(i);
    const int n = full->body_geomnum[ob];
    if (m->body_geomnum[pb] != n || m->body_sameframe[pb] != full->body_sameframe[ob] ||
        m->body_simple[pb] != full->body_simple[ob] || full->body_jntnum[ob] != 1) {
      return false;
    }
    const int og0 = full->body_geomadr[ob], pg0 = m->body_geomadr[pb];
    for (int g = 0; g < n; ++g) {
      if (m->geom_type[pg0 + g] != full->geom_type[og0 + g] || m->geom_sameframe[pg0 + g] != full->geom_sameframe[og0 + g] ||
          m->geom_dataid[pg0 + g] != full->geom_dataid[og0 + g]) {
        return false;
      }
    }
    m->body_mass[pb] = full->body_mass[ob];
    m->body_subtreemass[pb] = full->body_mass[ob];
    CopyRow(full->body_inertia, m->body_inertia, ob, pb, 3);
    CopyRow(full->body_ipos, m->body_ipos, ob, pb, 3);
    CopyRow(full->body_iquat, m->body_iquat, ob, pb, 4);
    CopyRow(full->body_invweight0, m->body_invweight0, ob, pb, 2);
    for (int g = 0; g < n; ++g) {
      CopyGeomContact(full, og0 + g, m, pg0 + g);
      r->geom.emplace_back(og0 + g, pg0 + g);
    }
    const int oj = full->body_jntadr[ob], pj = m->body_jntadr[pb];
    for (int q = 0; q < 7; ++q) r->qpos.emplace_back(full->jnt_qposadr[oj] + q, m->jnt_qposadr[pj] + q);
    for (int v = 0; v < 6; ++v) {
      const int ov = full->jnt_dofadr[oj] + v, pv = m->jnt_dofadr[pj] + v;
      m->dof_armature[pv] = full->dof_armature[ov];
      m->dof_damping[pv] = full->dof_damping[ov];
      m->dof_frictionloss[pv] = full->dof_frictionloss[ov];
      m->dof_invweight0[pv] = full->dof_invweight0[ov];
      m->dof_M0[pv] = full->dof_M0[ov];
      r->dof.emplace_back(ov, pv);
    }
    r->body.emplace_back(ob, pb);
  }
  r->assigned = awake;
  r->mapped = true;
  return true;
}

// Static proxies stand in for the touchable sleepers: fixed where each
// sleeps, touched as it is; the rest touch nothing.
bool ReducedStepping::AssignStatic(const mjModel* full, const mjData* d, Reduced* r, const std::vector<int>& touchable) {
  mjModel* m = r->m;
  r->assigned_static.assign(1, -1);
  for (int i = 0; i < r->statics; ++i) {
    const int pb = r->first_static_body + i, pg0 = m->body_geomadr[pb], n = m->body_geomnum[pb];
    if (i >= static_cast<int>(touchable.size())) {
      for (int g = pg0; g < pg0 + n; ++g) m->geom_contype[g] = m->geom_conaffinity[g] = 0;
      continue;
    }
    const int ob = touchable[i], og0 = full->body_geomadr[ob];
    if (full->body_geomnum[ob] != n || full->body_jntnum[ob] != 1) return false;
    const mjtNum* q = d->qpos + full->jnt_qposadr[full->body_jntadr[ob]];  // where it sleeps
    std::copy(q, q + 3, m->body_pos + 3 * pb);
    std::copy(q + 3, q + 7, m->body_quat + 4 * pb);
    CopyRow(full->body_invweight0, m->body_invweight0, ob, pb, 2);
    for (int g = 0; g < n; ++g) {
      const int og = og0 + g, pg = pg0 + g;
      if (m->geom_type[pg] != full->geom_type[og] || m->geom_sameframe[pg] != full->geom_sameframe[og] ||
          m->geom_dataid[pg] != full->geom_dataid[og]) {
        return false;
      }
      CopyGeomContact(full, og, m, pg);
    }
  }
  r->assigned_static = touchable;
  return true;
}

bool ReducedStepping::Step(const mjModel* full, mjData* d, const std::vector<int>& awake,
                           const std::vector<int>& touchable) {
  const int k = static_cast<int>(awake.size());
  const bool fits = k <= kMaxProxies && static_cast<int>(touchable.size()) <= kMaxStaticProxies;
  Reduced* r = fits ? ModelFor(full, k, static_cast<int>(touchable.size())) : nullptr;
  if (r && (!r->mapped || r->assigned != awake) && !Assign(full, r, awake)) r = nullptr;
  if (r && r->assigned_static != touchable && !AssignStatic(full, d, r, touchable)) r = nullptr;
  if (!r) {
    ++refused_;
    return false;
  }
  mjModel* m = r->m;
  mjData* rd = r->d;
  m->opt = full->opt;
  for (auto [f, i] : r->cam) {  // a camera moved while the twin runs (SetMount)
    CopyRow(full->cam_pos, m->cam_pos, f, i, 3), CopyRow(full->cam_quat, m->cam_quat, f, i, 4);
    CopyRow(full->cam_pos0, m->cam_pos0, f, i, 3), CopyRow(full->cam_mat0, m->cam_mat0, f, i, 9);
    m->cam_fovy[i] = full->cam_fovy[f];
  }
  rd->time = d->time;
  for (auto [f, i] : r->qpos) rd->qpos[i] = d->qpos[f];
  for (auto [f, i] : r->dof) {
    rd->qvel[i] = d->qvel[f];
    rd->qacc_warmstart[i] = d->qacc_warmstart[f];
    rd->qfrc_applied[i] = d->qfrc_applied[f];
  }
  for (auto [f, i] : r->body) CopyRow(d->xfrc_applied, rd->xfrc_applied, f, i, 6);
  std::copy(d->ctrl, d->ctrl + full->nu, rd->ctrl);
  std::copy(d->act, d->act + full->na, rd->act);

  mj_step(m, rd);

  d->time = rd->time;
  for (auto [f, i] : r->qpos) d->qpos[f] = rd->qpos[i];
  for (auto [f, i] : r->dof) {
    d->qvel[f] = rd->qvel[i];
    d->qacc[f] = rd->qacc[i];
    d->qacc_warmstart[f] = rd->qacc_warmstart[i];
  }
  std::copy(rd->act, rd->act + full->na, d->act);
  // Where mj_step leaves them: at the step's start.
  for (auto [f, i] : r->body) {
    CopyRow(rd->xpos, d->xpos, i, f, 3), CopyRow(rd->xquat, d->xquat, i, f, 4), CopyRow(rd->xmat, d->xmat, i, f, 9);
    CopyRow(rd->xipos, d->xipos, i, f, 3), CopyRow(rd->ximat, d->ximat, i, f, 9);
  }
  for (auto [f, i] : r->geom) CopyRow(rd->geom_xpos, d->geom_xpos, i, f, 3), CopyRow(rd->geom_xmat, d->geom_xmat, i, f, 9);
  for (auto [f, i] : r->site) CopyRow(rd->site_xpos, d->site_xpos, i, f, 3), CopyRow(rd->site_xmat, d->site_xmat, i, f, 9);
  for (auto [f, i] : r->cam) CopyRow(rd->cam_xpos, d->cam_xpos, i, f, 3), CopyRow(rd->cam_xmat, d->cam_xmat, i, f, 9);
  for (auto [f, i] : r->light) CopyRow(rd->light_xpos, d->light_xpos, i, f, 3), CopyRow(rd->light_xdir, d->light_xdir, i, f, 3);
  for (int w = 0; w < mjNWARNING; ++w) {
    if (!rd->warning[w].number) continue;
    d->warning[w].number += rd->warning[w].number;
    d->warning[w].lastinfo = rd->warning[w].lastinfo;
    rd->warning[w].number = 0;
  }
  ++taken_;
  return true;
}

}  // namespace mearm::sim
