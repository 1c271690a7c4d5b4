// Procedural mannequin: superellipsoids (Barr 1981) for the trunk, head and palms, sphere-swept
// tapered capsules for limbs and phalanges. Shapes are laid out in rest-pose world coordinates
// (metres) from the skeleton's rest joint positions, then stored relative to the joint they are
// attached to.
#include "render/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <initializer_list>
#include <string>
#include <vector>

#include "render/error.h"

namespace gesturelab::render {

std::size_t Mannequin::triangleCount() const {
  std::size_t n = 0;
  for (const PartMesh& p : parts) n += p.triangleCount();
  return n;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

using glm::dvec3;

double spow(double x, double e) { return x < 0 ? -std::pow(-x, e) : std::pow(x, e); }

// Appends shapes to one part; positions are given in rest-pose world coordinates and stored
// relative to `origin` (the joint's rest position).
class PartBuilder {
 public:
  PartBuilder(PartMesh& part, const dvec3& origin)
      : part_(part), origin_(origin), skin_{part.joint, part.joint, 0.0f} {}

  // Superellipsoid |x/rx|^(2/e) + |y/ry|^(2/e) + |z/rz|^(2/e) = 1 about `centre` (e = 1: an
  // ellipsoid; smaller e: boxier). `slices` around y, `stacks` from pole to pole.
  void superellipsoid(const dvec3& centre, const dvec3& radii, double e, int slices, int stacks) {
    const std::uint32_t base = begin();
    auto emit = [&](double v, double u) {
      const dvec3 d(std::cos(v) * std::sin(u), std::sin(v), std::cos(v) * std::cos(u));
      const dvec3 p = centre + radii * dvec3(spow(d.x, e), spow(d.y, e), spow(d.z, e));
      // Normal: gradient of the implicit function, grad_i ~ sgn(d_i) |d_i|^(2-e) / r_i.
      const dvec3 g = dvec3(spow(d.x, 2 - e), spow(d.y, 2 - e), spow(d.z, 2 - e)) / radii;
      add(p, g);
    };
    emit(-kPi / 2, 0.0);  // bottom pole
    for (int i = 1; i < stacks; ++i) {
      const double v = -kPi / 2 + kPi * i / stacks;
      for (int j = 0; j < slices; ++j) emit(v, 2 * kPi * j / slices);
    }
    emit(kPi / 2, 0.0);  // top pole
    connectRings(base, stacks - 1, slices);
    finish();
  }

  void sphere(const dvec3& centre, double r, int slices, int stacks) {
    superellipsoid(centre, dvec3(r), 1.0, slices, stacks);
  }

  // The convex hull of a sphere of radius ra at `a` and one of radius rb at `b` (a tapered
  // capsule), with exact smooth normals: the cone is tangent to both spheres at the polar angle
  // alpha, sin(alpha) = (ra - rb) / |b - a|. `cap_rings` rings per spherical cap.
  void capsule(const dvec3& a, const dvec3& b, double ra, double rb, int slices, int cap_rings) {
    const dvec3 axis = b - a;
    const double len = glm::length(axis);
    const dvec3 d = axis / len;
    const dvec3 helper = std::abs(d.y) < 0.9 ? dvec3(0, 1, 0) : dvec3(1, 0, 0);
    const dvec3 e1 = glm::normalize(glm::cross(d, helper));
    const dvec3 e2 = glm::cross(d, e1);
    const double alpha = std::asin(std::clamp((ra - rb) / len, -0.99, 0.99));
    const std::uint32_t base = begin();
    // Profile: polar angle phi measured from the equator towards +d.
    auto ring = [&](const dvec3& c, double r, double phi, bool pole) {
      if (pole) {
        add(c + r * std::sin(phi) * d, std::sin(phi) * d);
        return;
      }
      for (int j = 0; j < slices; ++j) {
        const double t = 2 * kPi * j / slices;
        const dvec3 radial = std::cos(t) * e1 + std::sin(t) * e2;
        const dvec3 n = std::sin(phi) * d + std::cos(phi) * radial;
        add(c + r * n, n);
      }
    };
    ring(a, ra, -kPi / 2, true);
    for (int k = 1; k <= cap_rings; ++k) {
      ring(a, ra, -kPi / 2 + (alpha + kPi / 2) * k / cap_rings, false);
    }
    for (int k = 0; k < cap_rings; ++k) {
      ring(b, rb, alpha + (kPi / 2 - alpha) * k / cap_rings, false);
    }
    ring(b, rb, kPi / 2, true);
    connectRings(base, 2 * cap_rings, slices);
    finish();
  }

  // A closed tube along +y through horizontal superellipse cross-sections
  // |x/rx|^(2/e) + |(z-zc)/rz|^(2/e) = 1 at the heights of `rings` (bottom to top), closed by a
  // vertex `cap` metres below the first and above the last ring. Normals: area-weighted face
  // normals, averaged per vertex (smooth).
  struct LoftRing {
    double y, rx, rz, zc;
    SkinWeight skin;  // joint_a < 0: rigid on the part's joint
  };
  void loft(const std::vector<LoftRing>& rings, double e, int slices, double cap) {
    const std::uint32_t base = begin();
    const LoftRing &lo = rings.front(), &hi = rings.back();
    std::vector<dvec3> p;
    const SkinWeight rigid = skin_;
    const auto ringSkin = [&](const LoftRing& r) { return r.skin.joint_a < 0 ? rigid : r.skin; };
    p.emplace_back(0.0, lo.y - cap, lo.zc);
    skin_ = ringSkin(lo);
    add(p.back(), dvec3(0, -1, 0));  // normals filled in below
    for (const LoftRing& r : rings) {
      skin_ = ringSkin(r);
      for (int j = 0; j < slices; ++j) {
        const double t = 2 * kPi * j / slices;
        p.emplace_back(r.rx * spow(std::sin(t), e), r.y, r.zc + r.rz * spow(std::cos(t), e));
        add(p.back(), dvec3(0, 1, 0));
      }
    }
    p.emplace_back(0.0, hi.y + cap, hi.zc);
    skin_ = ringSkin(hi);
    add(p.back(), dvec3(0, 1, 0));
    skin_ = rigid;
    connectRings(base, static_cast<int>(rings.size()), slices);
    // Orient outwards: the first side triangle's normal must point away from the axis.
    auto& idx = part_.indices;
    auto at = [&](std::size_t k) { return p[idx[k] - base]; };
    {
      const std::size_t t = firstIndex_ + 3;  // a side (band) triangle
      const dvec3 n = glm::cross(at(t + 1) - at(t), at(t + 2) - at(t));
      const dvec3 c = (at(t) + at(t + 1) + at(t + 2)) / 3.0;
      if (glm::dot(n, dvec3(c.x, 0.0, c.z - lo.zc)) < 0) {
        for (std::size_t k = firstIndex_; k + 2 < idx.size(); k += 3)
          std::swap(idx[k + 1], idx[k + 2]);
      }
    }
    std::vector<dvec3> acc(p.size(), dvec3(0.0));
    for (std::size_t k = firstIndex_; k + 2 < idx.size(); k += 3) {
      const dvec3 n = glm::cross(at(k + 1) - at(k), at(k + 2) - at(k));
      for (int v = 0; v < 3; ++v) acc[idx[k + static_cast<std::size_t>(v)] - base] += n;
    }
    for (std::size_t v = 0; v < p.size(); ++v)
      part_.normals[base + v] = glm::vec3(glm::normalize(acc[v]));
  }

 private:
  std::uint32_t begin() const { return static_cast<std::uint32_t>(part_.positions.size()); }
  std::size_t firstIndex_ = 0;

  void add(const dvec3& p, const dvec3& n) {
    part_.positions.emplace_back(p - origin_);
    part_.normals.emplace_back(glm::normalize(n));
    part_.skin.push_back(skin_);
  }

  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    part_.indices.insert(part_.indices.end(), {a, b, c});
  }

  // Vertices from `base`: a pole, `rings` rings of `slices` vertices, a pole.
  void connectRings(std::uint32_t base, int rings, int slices) {
    firstIndex_ = part_.indices.size();
    const auto n = static_cast<std::uint32_t>(slices);
    const std::uint32_t bottom = base, first_ring = base + 1;
    const std::uint32_t top = first_ring + static_cast<std::uint32_t>(rings) * n;
    for (std::uint32_t j = 0; j < n; ++j) {
      const std::uint32_t j1 = (j + 1) % n;
      tri(bottom, first_ring + j1, first_ring + j);
      for (int r = 0; r + 1 < rings; ++r) {
        const std::uint32_t r0 = first_ring + static_cast<std::uint32_t>(r) * n;
        const std::uint32_t r1 = r0 + n;
        tri(r0 + j, r0 + j1, r1 + j1);
        tri(r0 + j, r1 + j1, r1 + j);
      }
      const std::uint32_t last = first_ring + static_cast<std::uint32_t>(rings - 1) * n;
      tri(last + j, last + j1, top);
    }
  }

  // Makes every new triangle wind counter-clockwise seen from outside (along its normals).
  void finish() {
    auto& idx = part_.indices;
    for (std::size_t t = firstIndex_; t + 2 < idx.size(); t += 3) {
      const glm::vec3 &a = part_.positions[idx[t]], &b = part_.positions[idx[t + 1]],
                      &c = part_.positions[idx[t + 2]];
      const glm::vec3 n =
          part_.normals[idx[t]] + part_.normals[idx[t + 1]] + part_.normals[idx[t + 2]];
      if (glm::dot(glm::cross(b - a, c - a), n) < 0) std::swap(idx[t + 1], idx[t + 2]);
    }
  }

  PartMesh& part_;
  dvec3 origin_;
  SkinWeight skin_;  // given to the vertices added next
};

class MannequinBuilder {
 public:
  explicit MannequinBuilder(const synth::Skeleton& skel)
      : skel_(skel), rest_(synth::forwardKinematics(skel, synth::restPose(skel))) {}

  int joint(const std::string& name) const {
    const int j = skel_.find(name);
    if (j < 0) throw RenderError("mannequin", "the skeleton has no joint '" + name + "'");
    return j;
  }
  dvec3 pos(const std::string& name) const { return rest_[static_cast<std::size_t>(joint(name))]; }
  // Rest offset from `name` to its first child, or its end site for a leaf.
  dvec3 boneVector(const std::string& name) const {
    const int j = joint(name);
    for (std::size_t c = 0; c < skel_.joints.size(); ++c) {
      if (skel_.joints[c].parent == j) return skel_.joints[c].offset;
    }
    return skel_.joints[static_cast<std::size_t>(j)].end_site;
  }

  PartBuilder part(const std::string& name, const std::string& joint_name, Material m,
                   Attachment att = Attachment::Joint) {
    PartMesh p;
    p.name = name;
    p.joint = joint(joint_name);
    p.attachment = att;
    p.material = m;
    out_.parts.push_back(std::move(p));
    return PartBuilder(out_.parts.back(), pos(joint_name));
  }

  Mannequin build();

 private:
  void arm(synth::Side side);
  const synth::Skeleton& skel_;
  std::vector<dvec3> rest_;
  Mannequin out_;
};

Mannequin MannequinBuilder::build() {
  // Each part(...) builder is used within one statement: its reference into out_.parts stays valid.
  const double hip = pos("pelvis").y, skull = pos("head").y, neck = pos("neck").y;
  const double head_top = skull + boneVector("head").y;
  const double hw = std::abs(pos("r_shoulder").x), sh = pos("r_shoulder").y;
  const double s = hw / 0.18;  // trunk width scale against the default agent
  // Trunk: trousers (rigid on the pelvis) and a shirt that bends smoothly over the pelvis, spine
  // and chest joints (linear blend skinning per ring), its hem over the trousers' waist. Rows:
  // height as a fraction u of hip .. shoulder (u = 0 at the hip joint, 1 at the shoulder
  // joints), half width (x), half depth (z) and the z of the centre, metres for the default
  // agent (scaled by s), and the skinning of the ring.
  const int jp = joint("pelvis"), js = joint("spine"), jc = joint("chest");
  struct Row {
    double u, rx, rz, zc;
    SkinWeight skin;
  };
  const auto rings = [&](std::initializer_list<Row> rows) {
    std::vector<PartBuilder::LoftRing> out;
    for (const Row& r : rows) {
      out.push_back({hip + r.u * (sh - hip), r.rx * s, r.rz * s, r.zc * s, r.skin});
    }
    return out;
  };
  const SkinWeight rigid{};  // on the part's own joint
  part("trousers", "pelvis", Material::Trousers)
      .loft(rings({{-0.34, 0.150, 0.100, 0.0, rigid},
                   {-0.12, 0.165, 0.108, 0.0, rigid},
                   {0.06, 0.155, 0.101, 0.0, rigid},
                   {0.20, 0.146, 0.096, 0.003, rigid}}),
            0.8, 16, 0.02);
  part("shirt", "spine", Material::Shirt)
      .loft(rings({{0.12, 0.160, 0.105, 0.003, {jp, js, 0.3f}},
                   {0.32, 0.147, 0.098, 0.006, {js, js, 0.0f}},
                   {0.53, 0.152, 0.101, 0.006, {js, jc, 0.5f}},
                   {0.75, 0.166, 0.108, 0.004, {jc, jc, 0.0f}},
                   {0.91, 0.170, 0.104, 0.0, {jc, jc, 0.0f}},
                   {1.02, 0.163, 0.092, -0.004, {jc, jc, 0.0f}},
                   {1.10, 0.118, 0.074, -0.008, {jc, jc, 0.0f}},
                   {1.17, 0.068, 0.058, -0.010, {jc, jc, 0.0f}}}),
            0.78, 20, 0.008);
  part("neck", "neck", Material::Skin)
      .capsule({0, neck - 0.05, -0.012}, {0, skull + 0.03, -0.006}, 0.050 * s, 0.046 * s, 12, 2);

  // Head: a slightly boxy ellipsoid from the skull base to the head top, face towards +z.
  const double hs = (head_top - skull) / 0.19;
  const dvec3 hc(0, 0.5 * (skull + head_top) - 0.006 * hs, 0.008 * hs);
  const dvec3 hr(0.077 * hs, 0.5 * (head_top - skull) + 0.012 * hs, 0.092 * hs);
  const double he = 0.85;
  part("head", "head", Material::Skin).superellipsoid(hc, hr, he, 18, 12);
  part("hair", "head", Material::Hair)
      .superellipsoid(hc + dvec3(0, 0.014, -0.016) * hs, hr * dvec3(1.06, 0.97, 0.98), 0.8, 14, 9);
  // A point on the face (the head surface's +z side) at lateral dx and height dy from the centre.
  auto face = [&](double dx, double dy) {
    const double t =
        1.0 - std::pow(std::abs(dx / hr.x), 2 / he) - std::pow(std::abs(dy / hr.y), 2 / he);
    return dvec3(dx, hc.y + dy, hc.z + hr.z * std::pow(std::max(t, 0.0), he / 2));
  };
  for (const double sx : {-1.0, 1.0}) {
    const std::string side = sx < 0 ? "r_" : "l_";
    const dvec3 eye = face(sx * 0.030 * hs, 0.026 * hs) - dvec3(0, 0, 0.006 * hs);
    const double eye_r = 0.0112 * hs;
    const Attachment lid = sx < 0 ? Attachment::RightEye : Attachment::LeftEye;
    // The lids meet 40% of the eye's radius below its centre: a blink is mostly the upper lid.
    out_.eye_pivot[sx < 0 ? 0 : 1] = glm::vec3(eye - dvec3(0, 0.4 * eye_r, 0) - pos("head"));
    part(side + "eye", "head", Material::EyeWhite, lid).sphere(eye, eye_r, 8, 5);
    part(side + "pupil", "head", Material::Pupil, lid)
        .sphere(eye + dvec3(0.0012 * sx, 0, 0.0075) * hs, 0.0054 * hs, 6, 4);
    part(side + "brow", "head", Material::Hair)
        .capsule(face(sx * 0.016 * hs, 0.047 * hs) - dvec3(0, 0, 0.002 * hs),
                 face(sx * 0.044 * hs, 0.044 * hs) - dvec3(0, 0, 0.002 * hs), 0.0038 * hs,
                 0.0032 * hs, 6, 1);
  }
  part("nose", "head", Material::Skin)
      .superellipsoid(face(0, -0.012 * hs) + dvec3(0, 0, 0.002), dvec3(0.011, 0.018, 0.017) * hs,
                      1.0, 8, 5);
  const dvec3 mouth = face(0, -0.05 * hs) - dvec3(0, 0, 0.004 * hs);
  out_.mouth_centre = glm::vec3(mouth - pos("head"));
  out_.head_joint = joint("head");
  part("mouth", "head", Material::Mouth, Attachment::Mouth)
      .superellipsoid(mouth, dvec3(0.027, 0.013, 0.012) * hs, 0.9, 10, 6);

  arm(synth::Side::Right);
  arm(synth::Side::Left);
  // Parts whose vertices all follow their own joint are rigid: no skin table.
  for (PartMesh& p : out_.parts) {
    bool rigid_part = true;
    for (const SkinWeight& w : p.skin) {
      if (!(w.joint_a == p.joint && (w.joint_b == p.joint || w.weight_b == 0.0f)))
        rigid_part = false;
    }
    if (rigid_part) p.skin.clear();
  }
  return std::move(out_);
}

void MannequinBuilder::arm(synth::Side side) {
  const bool right = side == synth::Side::Right;
  const std::string p = right ? "r_" : "l_";
  const Material hand = right ? Material::HandRight : Material::HandLeft;
  const dvec3 shoulder = pos(p + "shoulder"), elbow = pos(p + "elbow"), wrist = pos(p + "wrist");
  const double s = std::abs(shoulder.x) / 0.18;

  // The shoulder cap is a sphere about the shoulder joint, which the arm's rotation leaves as it
  // is: it rides on the clavicle (which breathing raises; in the renderer's arm layer).
  part(p + "shoulder", p + "clavicle", Material::Sleeve).sphere(shoulder, 0.058 * s, 16, 10);
  // Ten sides: at 640x480 a sleeve is some 19 px in radius, so a ten-sided silhouette departs
  // from the circle by under a pixel, and the per-pixel normals keep the shading round. Each side
  // is a pair of long thin triangles, which llvmpipe's multisampled rasteriser pays for per block
  // they cross: with 14 sides the whole render took some 6-12 % longer (tests/bench render_bench).
  part(p + "upper_arm", p + "shoulder", Material::Sleeve)
      .capsule(shoulder, elbow, 0.047 * s, 0.040 * s, 10, 2);
  part(p + "forearm", p + "elbow", Material::Sleeve)
      .capsule(elbow, wrist, 0.039 * s, 0.030 * s, 10, 2);

  // Hand (wrist to fingertips), scaled with the hand length (wrist to middle fingertip).
  const dvec3 mid1 = pos(p + "middle1");
  const double palm_len = wrist.y - mid1.y;
  const double k = (palm_len / 0.45) / 0.18;
  const double z_front = pos(p + "index1").z - wrist.z, z_back = pos(p + "pinky1").z - wrist.z;
  part(p + "wrist", p + "wrist", hand).sphere(wrist, 0.027 * k, 8, 4);
  part(p + "palm", p + "wrist", hand)
      .superellipsoid(
          wrist + dvec3(0, -0.5 * palm_len + 0.002, 0.5 * (z_front + z_back)),
          {0.0155 * k, 0.5 * palm_len + 0.008 * k, 0.5 * (z_front - z_back) + 0.0105 * k}, 0.45, 10,
          6);
  struct Finger {
    const char* name;
    double radius;
  };
  const std::array<Finger, 5> fingers = {{{"thumb", 0.0115},
                                          {"index", 0.0095},
                                          {"middle", 0.0098},
                                          {"ring", 0.0092},
                                          {"pinky", 0.0082}}};
  for (const Finger& f : fingers) {
    for (int seg = 1; seg <= 3; ++seg) {
      const std::string j = p + f.name + std::to_string(seg);
      const dvec3 a = pos(j), b = a + boneVector(j);
      const double r0 = f.radius * k * (1.0 - 0.07 * (seg - 1)),
                   r1 = f.radius * k * (1.0 - 0.07 * seg);
      // Six sides and conical ends (one cap ring): fingers are a few pixels wide at video sizes.
      part(j, j, hand).capsule(a, b, r0, r1, 6, 1);
    }
  }
  part(p + "wrist_marker", p + "wrist", right ? Material::MarkerRight : Material::MarkerLeft,
       Attachment::WristMarker)
      .sphere(wrist, 0.013, 8, 5);
}

}  // namespace

Mannequin buildMannequin(const synth::Skeleton& skeleton) {
  return MannequinBuilder(skeleton).build();
}

}  // namespace gesturelab::render
