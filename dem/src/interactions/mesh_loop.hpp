// The bead–mesh-wall contact loop (docs/model.md §4, mesh walls). A bead's contacts with a mesh:
// for each face near it, the face's closest point q (the face, an edge or a vertex); taken nearest
// first, a point counts unless it lies on or behind the tangent plane of a contact already taken,
// (q − q_k)·n_k ≤ 10⁻⁶ a. So the faces sharing an edge or a vertex give one contact there, a bead
// over one face of a flat or convex part of the mesh gets one (the others' points lie in or below
// its tangent plane) and a bead in a concave corner one per side. The contact law is the plane
// wall's with the normal n = (x − q)/|x − q|, the overlap a − |x − q| and the mesh's velocity at
// q; a contact keeps the tangential history of the bead's contact of the last step whose normal
// is nearest to its own (n·n_old > 1/2), else starts from none.
#pragma once
#include "contact_force.hpp"
#include "force_kernels.hpp"
#include <algorithm>

namespace fibredem::detail {

// A contact with the histories of one bead's last contacts: the one whose normal is nearest,
// not yet taken by another of its new contacts.
inline Vec3 matching_shear(const MeshWall::Contacts& old, size_t first, size_t last, const Vec3& n,
                           uint32_t& taken) {
  size_t best = last;
  double nearest = 0.5;
  for (size_t k = first; k < last && k - first < 32; ++k)
    if (!(taken >> (k - first) & 1u) && old.normal[k].dot(n) > nearest) {
      nearest = old.normal[k].dot(n);
      best = k;
    }
  if (best == last) return Vec3::Zero();
  taken |= 1u << (best - first);
  return old.shear[best];
}

template <class Normal, class Tangential, bool WithEnergy>
void mesh_loop(const ForceInput& in, const ForceOutput& out, ForceKernels& k, Energies* E) {
  constexpr bool Friction = Tangential::friction;
  const Beads& b = in.scene.beads;
  const double dt = in.dt;
  k.clear_parts();
  for (size_t m = 0; m < out.meshes.size(); ++m) {
    MeshWall& mesh = out.meshes[m];
    const MeshBins& bins = k.mesh_bins[m];
    const Mat3 R = mesh.orientation.toRotationMatrix(), Rt = R.transpose();  // body → world
    const MeshWall::Contacts& old = mesh.contacts;
    parallel::for_chunks(in.owned, k.threads,
                         [&, dt](int t, size_t begin, size_t end) FIBREDEM_LOOP_BODY {
      ForceKernels::Part& part = k.parts[t];
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      struct Candidate {
        double d2;
        int32_t face;
        Vec3 q;
      };
      std::vector<Candidate> near;
      std::vector<std::pair<Vec3, Vec3>> taken;  // (q, n) in the body frame
      size_t o = std::lower_bound(old.bead.begin(), old.bead.end(), static_cast<int32_t>(begin)) -
                 old.bead.begin();
      for (size_t i = begin; i < end; ++i) {
        const size_t first = o;
        while (o < old.size() && old.bead[o] == static_cast<int32_t>(i)) ++o;
        const Vec3 y = Rt * (b.x[i] - mesh.centre);  // the body frame
        const MeshBins::Span faces = bins.faces_near(y);
        if (faces.begin == faces.end) continue;
        const double a = b.radius[i];
        near.clear();
        for (const int32_t* f = faces.begin; f != faces.end; ++f) {
          const auto& v = mesh.faces[*f];
          const Vec3 q = closest_point_on_triangle(y, mesh.vertices[v[0]], mesh.vertices[v[1]],
                                                   mesh.vertices[v[2]]);
          const double d2 = (y - q).squaredNorm();
          if (d2 < a * a) near.push_back({d2, *f, q});
        }
        if (near.empty()) continue;
        std::sort(near.begin(), near.end(), [](const Candidate& p, const Candidate& q) {
          return p.d2 < q.d2 || (p.d2 == q.d2 && p.face < q.face);
        });
        taken.clear();
        uint32_t used = 0;
        for (const Candidate& c : near) {
          const double d = std::sqrt(c.d2);
          Vec3 nb;
          if (d > 1e-12 * a) {
            nb = (y - c.q) / d;
          } else {  // the centre on the face: its normal, toward the side the bead came from
            const auto& v = mesh.faces[c.face];
            nb = (mesh.vertices[v[1]] - mesh.vertices[v[0]])
                     .cross(mesh.vertices[v[2]] - mesh.vertices[v[0]])
                     .normalized();
          }
          bool hidden = false;
          for (const auto& [qk, nk] : taken) hidden |= (c.q - qk).dot(nk) <= 1e-6 * a;
          if (hidden) continue;
          taken.emplace_back(c.q, nb);
          const Vec3 n = R * nb, p = mesh.centre + R * c.q;
          const double delta = a - d;
          const double cr = a - 0.5 * delta;
          const double meff = b.inv_mass[i] > 0 ? 1 / b.inv_mass[i] : 0;
          const Vec3 vw = mesh.velocity_at(p);
          Vec3 s = Vec3::Zero();
          if constexpr (Friction) s = matching_shear(old, first, o, n, used);
          V3 en, vr, wsum = {0, 0, 0}, shear;
          for (int c3 = 0; c3 < 3; ++c3) {
            en[c3] = n[c3];
            vr[c3] = b.v[i][c3] - vw[c3];
            shear[c3] = s[c3];
            if constexpr (Friction) wsum[c3] = cr * b.w[i][c3];
          }
          Energies* Ew = nullptr;
          Energies local;
          if constexpr (WithEnergy) Ew = &local;
          const auto load =
              contact_force<Normal, Tangential, WithEnergy>(k.pair(b.material[i], mesh.material),
                                                            en, delta, a, meff, cr, 0, vr, wsum,
                                                            shear, dt, Ew);
          if constexpr (WithEnergy)
            part.energies.wall += local.contact_normal + local.contact_tangential;
          const Vec3 F(load.force[0], load.force[1], load.force[2]);
          out.f[i] += F;
          if constexpr (Friction)
            out.t[i] += Vec3(load.torque_i[0], load.torque_i[1], load.torque_i[2]);
          force -= F;
          torque -= (p - mesh.centre).cross(F);
          part.mesh_contacts.push_back(static_cast<int32_t>(i), n,
                                       Vec3(shear[0], shear[1], shear[2]));
        }
      }
      part.wall_force = force;
      part.wall_torque = torque;
    });
    // In thread order: the chunks are in bead order, so the list stays sorted.
    mesh.contacts.clear();
    mesh.force.setZero();
    mesh.torque.setZero();
    for (ForceKernels::Part& part : k.parts) {
      mesh.contacts.append(part.mesh_contacts);
      part.mesh_contacts.clear();
      mesh.force += part.wall_force;
      mesh.torque += part.wall_torque;
    }
  }
  k.combine_parts(E);
}

}  // namespace fibredem::detail
