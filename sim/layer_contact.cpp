#include "sim/layer_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cb::sim {
namespace {

// Barycentric coordinates of p's projection onto the plane of (a, b, c); false for a
// degenerate face.
bool Barycentric(const btVector3& p, const btVector3& a, const btVector3& b, const btVector3& c,
                 btScalar* u, btScalar* v, btScalar* w) {
  const btVector3 e0 = b - a, e1 = c - a, d = p - a;
  const btScalar d00 = btDot(e0, e0), d01 = btDot(e0, e1), d11 = btDot(e1, e1);
  const btScalar d20 = btDot(d, e0), d21 = btDot(d, e1);
  const btScalar den = d00 * d11 - d01 * d01;
  if (den <= 1e-14f) return false;
  *v = (d11 * d20 - d01 * d21) / den;
  *w = (d00 * d21 - d01 * d20) / den;
  *u = 1 - *v - *w;
  return true;
}

// A node over a face's edge by less than this (barycentric) still counts as over the face, so
// that a node above the edge between two faces is held by both.
constexpr btScalar kEdgeSlack = 0.05f;
// Faces with a vertex this many rings from the node (or closer) are left to the links.
constexpr int kNeighbourRings = 2;
// A node this far over a face's edge (barycentric) at the start of a step keeps the side it
// had then; further out it may legitimately come round the edge within the step.
constexpr btScalar kSideSlack = 0.25f;
// Candidates: nodes this far over a face's edge (barycentric) at the predicted positions.
constexpr btScalar kNearSlack = 0.5f;
// [m] candidates are found this much further out than the contact distance and kept until a
// node has moved half of it: a resting or slowly moving cloth finds them once in many steps.
constexpr btScalar kMargin = 0.003f;

// The denominator of a node-face correction, bounded below by the largest weight involved:
// with the node or some vertices fixed (held, or on the table), a vertex of small barycentric
// weight would otherwise be moved by many times the overlap.
btScalar Denominator(btScalar den, btScalar wp, const btScalar w[3]) {
  return std::max(den, std::max({wp, w[0], w[1], w[2]}));
}

}  // namespace

LayerContact::LayerContact(const ClothTopology& topology) : topo_(topology) {
  // cell of the candidate grid: the mean structural link rest length (one node spacing)
  double sum = 0;
  for (const auto& l : topo_.structural) sum += (topo_.rest[l[0]] - topo_.rest[l[1]]).norm();
  if (!topo_.structural.empty()) cell_ = static_cast<float>(sum / topo_.structural.size());
}

bool LayerContact::Neighbours(int p, int f) const {
  const auto& t = topo_.triangles[f];
  if (topo_.grid) {
    const int nx = topo_.nodes_x, pi = p % nx, pj = p / nx;
    for (uint32_t v : t)
      if (std::abs(pi - static_cast<int>(v) % nx) <= kNeighbourRings && std::abs(pj - static_cast<int>(v) / nx) <= kNeighbourRings)
        return true;
    return false;
  }
  for (uint32_t v : t)
    if (topo_.Near(p, static_cast<int>(v), kNeighbourRings)) return true;
  return false;
}

void LayerContact::Collect(const btSoftBody& cloth, const LayerContactParams& params) {
  params_ = params;
  pairs_.clear();
  const int n = cloth.m_nodes.size();
  if (n == 0) return;
  // the candidates stay valid while no node has moved more than half the margin from where it
  // was when they were found (a pair not found was then more than distance + margin apart)
  bool valid = static_cast<int>(ref_.size()) == n;
  const btScalar half2 = 0.25f * kMargin * kMargin;
  for (int k = 0; valid && k < n; ++k) {
    const btSoftBody::Node& nd = cloth.m_nodes[k];
    valid = (nd.m_x - ref_[k]).length2() <= half2 && (nd.m_q - ref_[k]).length2() <= half2;
  }
  if (!valid) FindCandidates(cloth);

  // this step's pairs: near the face's plane at the start or at the prediction, or crossing
  // it, and over the face (generously) at the prediction
  const btScalar d = params.distance;
  for (Candidate& c : candidates_) {
    const int p = c.node, f = c.face;
    const auto& t = topo_.triangles[f];
    const btSoftBody::Node& na = cloth.m_nodes[t[0]];
    const btSoftBody::Node& nb = cloth.m_nodes[t[1]];
    const btSoftBody::Node& nc = cloth.m_nodes[t[2]];
    const btSoftBody::Node& np = cloth.m_nodes[p];
    btVector3 nq = (nb.m_q - na.m_q).cross(nc.m_q - na.m_q);
    btVector3 nx = (nb.m_x - na.m_x).cross(nc.m_x - na.m_x);
    const btScalar nql = nq.length(), nxl = nx.length();
    if (nql <= 1e-12f || nxl <= 1e-12f) continue;
    nq /= nql;
    nx /= nxl;
    const btScalar dq = btDot(np.m_q - na.m_q, nq), dx = btDot(np.m_x - na.m_x, nx);
    if (std::min(std::abs(dq), std::abs(dx)) >= d && (dq > 0) == (dx > 0)) {
      c.side = 0;  // away from the plane: its side is plain when it comes back
      continue;
    }
    btScalar u, v, w;
    if (!Barycentric(np.m_x, na.m_x, nb.m_x, nc.m_x, &u, &v, &w) || u < -kNearSlack ||
        v < -kNearSlack || w < -kNearSlack)
      continue;
    if (c.side == 0) {
      // First near this face: the side at the start of the step when the node was over the
      // face then (it cannot have come round an edge), else its predicted side (it comes
      // round one). Then the pair keeps it while it stays near the plane: a node left a
      // little on the wrong side by an unconverged step is put back, not let through.
      const bool over_q = Barycentric(np.m_q, na.m_q, nb.m_q, nc.m_q, &u, &v, &w) &&
                          u > -kSideSlack && v > -kSideSlack && w > -kSideSlack;
      c.side = (over_q ? dq : dx) >= 0 ? 1 : -1;
    }
    // a pair that starts the step closer than the distance (or a node coming round the face's
    // edge close to its plane) separates at a bounded speed
    // (signed: a node found through the face, e.g. after an edge-edge crossing, comes back at
    // that speed too, never in one kick)
    const btScalar target = std::min(d, c.side * dq + params.separation_speed * params.time_step);
    // the pair's normal velocity before any contact this step (the prediction's motion)
    btScalar b[3];
    if (!Barycentric(np.m_x, na.m_x, nb.m_x, nc.m_x, &b[0], &b[1], &b[2])) continue;
    btVector3 move = np.m_x - np.m_q;
    int i = 0;
    for (const btSoftBody::Node* vtx : {&na, &nb, &nc})
      move -= (vtx->m_x - vtx->m_q) * std::clamp<btScalar>(b[i++], 0, 1);
    const btScalar vn0 = c.side * btDot(move, nx) / params.time_step;
    pairs_.push_back({p, f, static_cast<float>(c.side), target, 0.f, static_cast<float>(vn0)});
  }
}

void LayerContact::FindCandidates(const btSoftBody& cloth) {
  old_.swap(candidates_);  // sorted by (node, face): their sides carry over
  candidates_.clear();
  const int n = cloth.m_nodes.size();
  ref_.resize(n);
  for (int k = 0; k < n; ++k) ref_[k] = cloth.m_nodes[k].m_q;
  // per node, the box of its start and predicted positions
  box_lo_.resize(n);
  box_hi_.resize(n);
  btVector3 lo = cloth.m_nodes[0].m_x, hi = lo;
  for (int k = 0; k < n; ++k) {
    const btSoftBody::Node& nd = cloth.m_nodes[k];
    box_lo_[k] = nd.m_x;
    box_hi_[k] = nd.m_x;
    box_lo_[k].setMin(nd.m_q);
    box_hi_[k].setMax(nd.m_q);
    lo.setMin(box_lo_[k]);
    hi.setMax(box_hi_[k]);
  }
  const float c = cell_;
  const int gx = static_cast<int>((hi.x() - lo.x()) / c) + 1;
  const int gy = static_cast<int>((hi.y() - lo.y()) / c) + 1;
  const int gz = static_cast<int>((hi.z() - lo.z()) / c) + 1;
  const int64_t cells = int64_t{gx} * gy * gz;
  if (cells > 8'000'000) return;  // spread over metres: no folds to keep apart; health decides
  // nodes sorted into cells by their predicted position (counting sort: a fixed order)
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  order_.resize(n);
  auto cell_index = [&](btScalar v, btScalar l, int g) {
    return std::clamp(static_cast<int>((v - l) / c), 0, g - 1);
  };
  for (int k = 0; k < n; ++k) {
    const btVector3& x = cloth.m_nodes[k].m_x;
    cell_of_[k] = (cell_index(x.z(), lo.z(), gz) * gy + cell_index(x.y(), lo.y(), gy)) * gx +
                  cell_index(x.x(), lo.x(), gx);
    ++cell_start_[cell_of_[k] + 1];
  }
  for (int64_t i = 0; i < cells; ++i) cell_start_[i + 1] += cell_start_[i];
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int k = 0; k < n; ++k) order_[fill_[cell_of_[k]]++] = k;

  // a node whose box comes within distance + margin of a face's box is a candidate; nodes are
  // filed by predicted position, so the search box is grown by the largest motion as well
  btScalar motion = 0;
  for (int k = 0; k < n; ++k) motion = std::max(motion, (box_hi_[k] - box_lo_[k]).length());
  const btScalar d = params_.distance + kMargin;
  const btScalar reach = d + motion;
  const int faces = static_cast<int>(topo_.triangles.size());
  for (int f = 0; f < faces; ++f) {
    const auto& t = topo_.triangles[f];
    btVector3 flo = box_lo_[t[0]], fhi = box_hi_[t[0]];
    for (int i = 1; i < 3; ++i) {
      flo.setMin(box_lo_[t[i]]);
      fhi.setMax(box_hi_[t[i]]);
    }
    const int x0 = cell_index(flo.x() - reach, lo.x(), gx), x1 = cell_index(fhi.x() + reach, lo.x(), gx);
    const int y0 = cell_index(flo.y() - reach, lo.y(), gy), y1 = cell_index(fhi.y() + reach, lo.y(), gy);
    const int z0 = cell_index(flo.z() - reach, lo.z(), gz), z1 = cell_index(fhi.z() + reach, lo.z(), gz);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const int cidx = (z * gy + y) * gx + x;
          for (int s = cell_start_[cidx]; s < cell_start_[cidx + 1]; ++s) {
            const int p = order_[s];
            const btVector3& plo = box_lo_[p];
            const btVector3& phi = box_hi_[p];
            if (plo.x() > fhi.x() + d || phi.x() < flo.x() - d || plo.y() > fhi.y() + d ||
                phi.y() < flo.y() - d || plo.z() > fhi.z() + d || phi.z() < flo.z() - d)
              continue;
            if (p == static_cast<int>(t[0]) || p == static_cast<int>(t[1]) ||
                p == static_cast<int>(t[2]) || Neighbours(p, f))
              continue;
            candidates_.push_back({p, f, 0});
          }
        }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.node != b.node ? a.node < b.node : a.face < b.face;
  });
  for (size_t i = 0, j = 0; i < candidates_.size() && j < old_.size();) {
    Candidate& c = candidates_[i];
    const Candidate& o = old_[j];
    if (o.node < c.node || (o.node == c.node && o.face < c.face)) {
      ++j;
    } else if (o.node == c.node && o.face == c.face) {
      c.side = o.side;
      ++i;
      ++j;
    } else {
      ++i;
    }
  }
}

// A pair's geometry now: the face's vertices, its unit normal towards the node's side, the
// node's distance along it and its barycentric coordinates (unclamped) over the face.
struct LayerContact::PairView {
  btSoftBody::Node* v[3];
  btSoftBody::Node* node;
  btVector3 normal;
  btScalar dist;
  btScalar b[3];
  bool OverFace() const { return b[0] >= -kEdgeSlack && b[1] >= -kEdgeSlack && b[2] >= -kEdgeSlack; }
};

bool LayerContact::View(btSoftBody& cloth, const Pair& pr, PairView* out) const {
  const auto& t = topo_.triangles[pr.face];
  PairView& w = *out;
  for (int i = 0; i < 3; ++i) w.v[i] = &cloth.m_nodes[t[i]];
  w.node = &cloth.m_nodes[pr.node];
  w.normal = (w.v[1]->m_x - w.v[0]->m_x).cross(w.v[2]->m_x - w.v[0]->m_x);
  const btScalar len = w.normal.length();
  if (len <= 1e-12f) return false;
  w.normal *= pr.side / len;
  w.dist = btDot(w.node->m_x - w.v[0]->m_x, w.normal);
  return Barycentric(w.node->m_x, w.v[0]->m_x, w.v[1]->m_x, w.v[2]->m_x, &w.b[0], &w.b[1], &w.b[2]);
}

void LayerContact::Project(btSoftBody& cloth) {
  const btScalar floor = params_.floor + 0.0005f;
  for (Pair& pr : pairs_) {
    PairView pv;
    if (!View(cloth, pr, &pv) || pv.dist >= pr.target || !pv.OverFace()) continue;
    btSoftBody::Node* const* v = pv.v;
    btSoftBody::Node& np = *pv.node;
    const btVector3& nrm = pv.normal;
    const btScalar dist = pv.dist;
    const btScalar d = pr.target;
    btScalar (&b)[3] = pv.b;
    for (btScalar& bi : b) bi = std::clamp<btScalar>(bi, 0, 1);
    // held nodes do not move; a node lying on the table is not pushed into it
    const btScalar wp = np.m_im > 0 && !(np.m_x.z() <= floor && nrm.z() < 0) ? np.m_im : 0;
    btScalar w[3];
    btScalar den = wp;
    for (int i = 0; i < 3; ++i) {
      w[i] = v[i]->m_im > 0 && !(v[i]->m_x.z() <= floor && nrm.z() > 0) ? v[i]->m_im : 0;
      den += w[i] * b[i] * b[i];
    }
    if (den <= 0) continue;
    den = Denominator(den, wp, w);
    const btScalar corr = d - dist;
    const btScalar lambda = corr / den;
    const btVector3 dp = nrm * (lambda * wp);
    np.m_x += dp;
    for (int i = 0; i < 3; ++i) {
      const btVector3 dv = nrm * (-lambda * w[i] * b[i]);
      v[i]->m_x += dv;
    }
    pr.push += corr;
  }
}

void LayerContact::Friction(btSoftBody& cloth) const {
  const btScalar mu_s = params_.mu_static, mu_k = params_.mu_kinetic;
  for (const Pair& pr : pairs_) {
    if (pr.push <= 0) continue;
    PairView pv;
    if (!View(cloth, pr, &pv)) continue;
    btSoftBody::Node* const* v = pv.v;
    btSoftBody::Node& np = *pv.node;
    const btVector3& nrm = pv.normal;
    btScalar (&b)[3] = pv.b;
    btScalar sum = 0;
    for (btScalar& bi : b) sum += (bi = std::clamp<btScalar>(bi, 0, 1));
    if (sum <= 0) continue;
    for (btScalar& bi : b) bi /= sum;
    // the node's sliding over the face during this step, in the face's plane
    btVector3 slide = np.m_x - np.m_q;
    for (int i = 0; i < 3; ++i) slide -= (v[i]->m_x - v[i]->m_q) * b[i];
    slide -= nrm * btDot(slide, nrm);
    const btScalar sl = slide.length();
    if (sl <= 1e-9f) continue;
    const btScalar keep = sl < mu_s * pr.push ? 0 : std::max<btScalar>(0, 1 - mu_k * pr.push / sl);
    const btScalar wp = np.m_im;
    const btScalar w[3] = {v[0]->m_im, v[1]->m_im, v[2]->m_im};
    btScalar den = wp;
    for (int i = 0; i < 3; ++i) den += w[i] * b[i] * b[i];
    if (den <= 0) continue;
    den = Denominator(den, wp, w);
    const btVector3 fix = slide * (-(1 - keep) / den);
    np.m_x += fix * wp;
    for (int i = 0; i < 3; ++i) v[i]->m_x -= fix * (v[i]->m_im * b[i]);
  }
}

void LayerContact::RemoveApproach(btSoftBody& cloth) const {
  const btScalar reach = params_.distance * 1.05f;
  for (const Pair& pr : pairs_) {
    PairView pv;
    if (!View(cloth, pr, &pv) || pv.dist >= reach || !pv.OverFace()) continue;
    btSoftBody::Node* const* v = pv.v;
    btSoftBody::Node& np = *pv.node;
    const btVector3& nrm = pv.normal;
    btScalar (&b)[3] = pv.b;
    for (btScalar& bi : b) bi = std::clamp<btScalar>(bi, 0, 1);
    btVector3 vrel = np.m_v;
    for (int i = 0; i < 3; ++i) vrel -= v[i]->m_v * b[i];
    // inelastic: an approach stops; a separation is kept only as fast as the pair separated
    // before the contact pushed it (a push out of an overlap must not become a bounce that
    // comes back next step)
    const btScalar vn = btDot(vrel, nrm);
    const btScalar want = std::clamp<btScalar>(vn, 0, std::max<btScalar>(0, pr.vn0));
    if (vn == want) continue;
    const btScalar w[3] = {v[0]->m_im, v[1]->m_im, v[2]->m_im};
    btScalar den = np.m_im;
    for (int i = 0; i < 3; ++i) den += w[i] * b[i] * b[i];
    if (den <= 0) continue;
    den = Denominator(den, np.m_im, w);
    const btScalar lambda = (want - vn) / den;
    np.m_v += nrm * (lambda * np.m_im);
    for (int i = 0; i < 3; ++i) v[i]->m_v -= nrm * (lambda * v[i]->m_im * b[i]);
  }
}

}  // namespace cb::sim
