// The agent's skeleton, forward kinematics, ZXY Euler angles and the arm/hand pose setters.
//
// Frames: every joint's rest orientation is the world frame (docs/design.md: metres, +x the agent's
// left, +y up, +z towards the viewer), so a joint's local rotation is expressed in the rest axes
// and `Joint::offset` is both the rest offset in world axes and in the parent's local frame.
// Forward kinematics: world_rot[child] = world_rot[parent] * local[child],
// pos[child] = pos[parent] + world_rot[parent] * offset[child]; the root sits at Pose::root.
//
// Rest pose: standing, arms hanging straight down, palms facing the thighs (right palm normal +x,
// left -x), fingers pointing down (0,-1,0), thumbs forward (+z). The hand's rest frame is the
// world frame, so `hand_world = I` is the rest hand orientation.
//
// MPEG-4 names (`Joint::bap`) are the H-Anim 1.1 joint names that ISO/IEC 14496-2 (Annex C, body
// animation parameters) attaches BAPs to: HumanoidRoot, vl3 (lumbar), vt6 (thoracic), vc4
// (cervical), skullbase, {l,r}_sternoclavicular, _shoulder, _elbow, _wrist, _thumb1..3,
// _index1..3, _middle1..3, _ring1..3, _pinky1..3. Spine joints follow the "simplified spine" of
// GRETA's BAP converter (one joint each for lumbar, thoracic and cervical vertebrae).
#include "synth/skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <string>

#include "synth/error.h"

namespace gesturelab::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Finger names in FingerCurl order (thumb, index, middle, ring, little).
constexpr std::array<const char*, 5> kFingers = {"thumb", "index", "middle", "ring", "pinky"};

// Flexion at curl 1 per phalanx (radians): fingers 90/100/80 degrees (MCP/PIP/DIP), thumb
// 40/50/60 degrees (CMC/MCP/IP).
constexpr std::array<std::array<double, 3>, 5> kMaxFlexion = {{
    {40 * kDeg, 50 * kDeg, 60 * kDeg},
    {90 * kDeg, 100 * kDeg, 80 * kDeg},
    {90 * kDeg, 100 * kDeg, 80 * kDeg},
    {90 * kDeg, 100 * kDeg, 80 * kDeg},
    {90 * kDeg, 100 * kDeg, 80 * kDeg},
}};

// glm matrices are column-major: m[col][row]. at(m, r, c) reads row r, column c.
inline double at(const glm::dmat3& m, int r, int c) { return m[c][r]; }

glm::dmat3 rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  glm::dmat3 m(1.0);
  m[1][1] = c;
  m[1][2] = s;  // column 1 = (0, c, s)
  m[2][1] = -s;
  m[2][2] = c;  // column 2 = (0, -s, c)
  return m;
}

glm::dmat3 rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  glm::dmat3 m(1.0);
  m[0][0] = c;
  m[0][2] = -s;  // column 0 = (c, 0, -s)
  m[2][0] = s;
  m[2][2] = c;  // column 2 = (s, 0, c)
  return m;
}

glm::dmat3 rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  glm::dmat3 m(1.0);
  m[0][0] = c;
  m[0][1] = s;  // column 0 = (c, s, 0)
  m[1][0] = -s;
  m[1][1] = c;  // column 1 = (-s, c, 0)
  return m;
}

// Rotation by `angle` radians about the unit `axis` (Rodrigues).
glm::dmat3 axisAngle(const glm::dvec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  const double x = axis.x, y = axis.y, z = axis.z;
  glm::dmat3 m;
  m[0] = glm::dvec3(t * x * x + c, t * x * y + s * z, t * x * z - s * y);
  m[1] = glm::dvec3(t * x * y - s * z, t * y * y + c, t * y * z + s * x);
  m[2] = glm::dvec3(t * x * z + s * y, t * y * z - s * x, t * z * z + c);
  return m;
}

const char* sidePrefix(Side side) { return side == Side::Right ? "r_" : "l_"; }

int requireJoint(const Skeleton& skel, const std::string& name) {
  const int j = skel.find(name);
  if (j < 0) throw SynthError("skeleton has no joint '" + name + "'");
  return j;
}

void checkPose(const Skeleton& skel, const Pose& pose) {
  if (pose.local.size() != skel.joints.size()) {
    throw SynthError("pose has " + std::to_string(pose.local.size()) +
                     " local rotations, skeleton has " + std::to_string(skel.joints.size()) +
                     " joints");
  }
}

// Component of `w` perpendicular to the unit `u`, normalised; false if (nearly) parallel.
bool perpendicularUnit(const glm::dvec3& w, const glm::dvec3& u, glm::dvec3& out) {
  const glm::dvec3 p = w - glm::dot(w, u) * u;
  const double len = glm::length(p);
  if (!(len > 1e-9)) return false;
  out = p / len;
  return true;
}

}  // namespace

int Skeleton::find(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Skeleton Skeleton::build(const BodyDimensions& body) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(body.shoulder_height) || !positive(body.shoulder_half_width) ||
      !positive(body.upper_arm) || !positive(body.forearm) || !positive(body.hand) ||
      !positive(body.hip_height) || !positive(body.neck_height) || !positive(body.head_height)) {
    throw SynthError("body dimensions must be positive lengths (metres)");
  }
  if (!(body.hip_height < body.shoulder_height) || !(body.neck_height > body.shoulder_height) ||
      !(body.head_height > body.neck_height)) {
    throw SynthError(
        "body dimensions must satisfy hip_height < shoulder_height < neck_height < head_height");
  }

  Skeleton skel;
  auto add = [&skel](const std::string& name, int parent, glm::dvec3 offset, std::string bap,
                     glm::dvec3 end_site = glm::dvec3(0.0)) {
    Joint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.end_site = end_site;
    j.bap = std::move(bap);
    skel.joints.push_back(std::move(j));
    return static_cast<int>(skel.joints.size()) - 1;
  };

  // Trunk (world heights in metres). The lumbar joint sits 30% and the thoracic joint 70% of
  // the way from the hips to the shoulders; the skull base 5 cm above the neck joint (or half
  // way to head_height, whichever is lower); the head top as far above head_height as
  // head_height is above the neck.
  const double hip = body.hip_height, sh = body.shoulder_height;
  const double spine_y = hip + 0.3 * (sh - hip);
  const double chest_y = hip + 0.7 * (sh - hip);
  const double head_y =
      std::min(body.neck_height + 0.05, 0.5 * (body.neck_height + body.head_height));
  const double head_top = body.head_height + (body.head_height - body.neck_height);

  const int pelvis = add("pelvis", -1, {0.0, hip, 0.0}, "HumanoidRoot");
  const int spine = add("spine", pelvis, {0.0, spine_y - hip, 0.0}, "vl3");
  const int chest = add("chest", spine, {0.0, chest_y - spine_y, 0.0}, "vt6");
  const int neck = add("neck", chest, {0.0, body.neck_height - chest_y, 0.0}, "vc4");
  add("head", neck, {0.0, head_y - body.neck_height, 0.0}, "skullbase",
      {0.0, head_top - head_y, 0.0});

  for (Side side : {Side::Right, Side::Left}) {
    const std::string p = sidePrefix(side);
    const double sx = side == Side::Right ? -1.0 : 1.0;  // lateral direction of this side
    const double palm = -sx;                             // palm normal x: right +1, left -1
    const double hw = body.shoulder_half_width;
    // Sternoclavicular joint: 20% of the half width out from the midline, 3 cm below the
    // shoulder joint.
    const double clav_x = 0.2 * hw;
    const int clav =
        add(p + "clavicle", chest, {sx * clav_x, sh - 0.03 - chest_y, 0.0}, p + "sternoclavicular");
    const int shoulder = add(p + "shoulder", clav, {sx * (hw - clav_x), 0.03, 0.0}, p + "shoulder");
    const int elbow = add(p + "elbow", shoulder, {0.0, -body.upper_arm, 0.0}, p + "elbow");
    const int wrist = add(p + "wrist", elbow, {0.0, -body.forearm, 0.0}, p + "wrist");

    // Hand: L = wrist to middle fingertip; the palm (wrist to the middle knuckle) is 45% of it,
    // the three phalanges share the other 55% as 45/30/25 %. Fingers spread along z (index in
    // front, towards the thumb), scaled with the hand length.
    const double L = body.hand;
    const double k = L / 0.18;
    const double palm_len = 0.45 * L, phal = 0.55 * L;
    struct FingerGeom {
      const char* name;
      double palm_scale, length_scale, z;
    };
    const std::array<FingerGeom, 4> fingers = {{
        {"index", 0.97, 0.95, 0.022 * k},
        {"middle", 1.0, 1.0, 0.0},
        {"ring", 0.97, 0.95, -0.019 * k},
        {"pinky", 0.90, 0.78, -0.037 * k},
    }};

    // Thumb: carpometacarpal joint on the palm side and in front of the index, the three
    // segments (20/14/11 % of L) pointing down and forwards.
    const glm::dvec3 thumb_dir = glm::normalize(glm::dvec3(0.0, -1.0, 0.55));
    const int t1 = add(p + "thumb1", wrist, {palm * 0.012 * k, -0.06 * k, 0.024 * k}, p + "thumb1");
    const int t2 = add(p + "thumb2", t1, 0.20 * L * thumb_dir, p + "thumb2");
    add(p + "thumb3", t2, 0.14 * L * thumb_dir, p + "thumb3", 0.11 * L * thumb_dir);

    for (const FingerGeom& f : fingers) {
      const double len = phal * f.length_scale;
      const std::string n = p + f.name;
      const int f1 = add(n + "1", wrist, {0.0, -palm_len * f.palm_scale, f.z}, n + "1");
      const int f2 = add(n + "2", f1, {0.0, -0.45 * len, 0.0}, n + "2");
      const int f3 = add(n + "3", f2, {0.0, -0.30 * len, 0.0}, n + "3");
      skel.joints[static_cast<std::size_t>(f3)].end_site = {0.0, -0.25 * len, 0.0};
    }
  }
  return skel;
}

Pose restPose(const Skeleton& skel) {
  Pose pose;
  pose.root = skel.joints.empty() ? glm::dvec3(0.0) : skel.joints.front().offset;
  pose.local.assign(skel.joints.size(), glm::dmat3(1.0));
  return pose;
}

std::vector<glm::dvec3> forwardKinematics(const Skeleton& skel, const Pose& pose,
                                          std::vector<glm::dmat3>* world_rot) {
  checkPose(skel, pose);
  const std::size_t n = skel.joints.size();
  std::vector<glm::dvec3> pos(n);
  std::vector<glm::dmat3> local_rot;
  std::vector<glm::dmat3>& rot = world_rot ? *world_rot : local_rot;
  rot.assign(n, glm::dmat3(1.0));
  for (std::size_t j = 0; j < n; ++j) {
    const int parent = skel.joints[j].parent;
    if (parent < 0) {
      pos[j] = pose.root;
      rot[j] = pose.local[j];
    } else {
      const auto pj = static_cast<std::size_t>(parent);
      if (pj >= j) throw SynthError("skeleton joints must list parents before children");
      pos[j] = pos[pj] + rot[pj] * skel.joints[j].offset;
      rot[j] = rot[pj] * pose.local[j];
    }
  }
  return pos;
}

// R = Rz(e.z) Rx(e.x) Ry(e.y). Written out (c = cos, s = sin):
//   [ cz cy - sz sx sy   -sz cx   cz sy + sz sx cy ]
//   [ sz cy + cz sx sy    cz cx   sz sy - cz sx cy ]
//   [ -cx sy              sx      cx cy            ]
glm::dmat3 eulerZXYToMatrix(const glm::dvec3& e) { return rotZ(e.z) * rotX(e.x) * rotY(e.y); }

// Inverse of the above, x in [-pi/2, pi/2], y and z in (-pi, pi]. At the gimbal lock
// (cos x ~ 0) only z + y (x = +pi/2) or z - y (x = -pi/2) is determined; we return y = 0.
glm::dvec3 matrixToEulerZXY(const glm::dmat3& m) {
  const double sx = std::clamp(at(m, 2, 1), -1.0, 1.0);
  const double cx = std::hypot(at(m, 2, 0), at(m, 2, 2));
  glm::dvec3 e;
  e.x = std::atan2(sx, cx);
  if (cx > 1e-9) {
    e.y = std::atan2(-at(m, 2, 0), at(m, 2, 2));
    e.z = std::atan2(-at(m, 0, 1), at(m, 1, 1));
  } else {
    // sx = +-1, y := 0: column 0 is (cos z, sin z, 0).
    e.y = 0.0;
    e.z = std::atan2(at(m, 1, 0), at(m, 0, 0));
  }
  return e;
}

// Construction (all world axes):
//   u = unit shoulder->elbow, f = unit elbow->wrist, flexion = angle(u, f);
//   w = unit component of f perpendicular to u (the bend direction);
//   upper-arm world frame S = [ (-u) x w, -u, w ]: the rest bone direction (0,-1,0) maps to u and
//   the rest +z to the bend direction, so the elbow hinge is the upper arm's local x axis;
//   elbow local = Rx(-flexion) (a positive flexion swings the forearm from -y towards +z in the
//   upper arm's frame, i.e. forwards in the rest pose, for both arms);
//   forearm world F = S Rx(-flexion); wrist local = F^T hand_world; the clavicle keeps the
//   local rotation `pose` already has (identity at rest; synth/idle.h raises it with breathing)
//   and the shoulder joint is where it puts it; shoulder local = (clavicle world)^T S.
// Straight arm (sin(flexion) < 1e-9): the bend direction is undefined; we keep the previous
// upper-arm frame's z axis (pose.local as given), falling back to world +z, then +y, each
// projected perpendicular to u. Elbow twist is carried by the wrist's local rotation.
void setArmPose(const Skeleton& skel, Pose& pose, Side side, const glm::dvec3& elbow,
                const glm::dvec3& wrist, const glm::dmat3& hand_world) {
  checkPose(skel, pose);
  const std::string p = sidePrefix(side);
  const int clav = requireJoint(skel, p + "clavicle");
  const int shoulder = requireJoint(skel, p + "shoulder");
  const int elb = requireJoint(skel, p + "elbow");
  const int wr = requireJoint(skel, p + "wrist");
  const auto ci = static_cast<std::size_t>(clav), si = static_cast<std::size_t>(shoulder),
             ei = static_cast<std::size_t>(elb), wi = static_cast<std::size_t>(wr);

  std::vector<glm::dmat3> rot;
  const std::vector<glm::dvec3> pos = forwardKinematics(skel, pose, &rot);
  const glm::dmat3& clav_world = rot[ci];
  const glm::dmat3 prev_upper = clav_world * pose.local[si];

  const glm::dvec3 shoulder_pos = pos[si];
  const glm::dvec3 upper_vec = elbow - shoulder_pos;
  const glm::dvec3 fore_vec = wrist - elbow;
  const double upper_len = glm::length(upper_vec), fore_len = glm::length(fore_vec);
  if (!(upper_len > 1e-12) || !(fore_len > 1e-12)) {
    throw SynthError("setArmPose: elbow or wrist coincides with its parent joint");
  }
  const glm::dvec3 u = upper_vec / upper_len;
  const glm::dvec3 f = fore_vec / fore_len;
  const double sin_flex = glm::length(glm::cross(u, f));
  const double flexion = std::atan2(sin_flex, glm::dot(u, f));

  glm::dvec3 w;
  if (!(sin_flex > 1e-9) || !perpendicularUnit(f, u, w)) {
    if (!perpendicularUnit(prev_upper[2], u, w) &&
        !perpendicularUnit(glm::dvec3(0.0, 0.0, 1.0), u, w)) {
      perpendicularUnit(glm::dvec3(0.0, 1.0, 0.0), u, w);
    }
  }
  glm::dmat3 upper_world;
  upper_world[0] = glm::cross(-u, w);
  upper_world[1] = -u;
  upper_world[2] = w;

  const glm::dmat3 elbow_local = rotX(-flexion);
  const glm::dmat3 fore_world = upper_world * elbow_local;

  pose.local[si] = glm::transpose(clav_world) * upper_world;
  pose.local[ei] = elbow_local;
  pose.local[wi] = glm::transpose(fore_world) * hand_world;
}

glm::dvec3 restPalmNormal(Side side) {
  return side == Side::Right ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(-1.0, 0.0, 0.0);
}

glm::dvec3 fingerFlexionAxis(const Skeleton& skel, int joint) {
  if (joint < 0 || joint >= static_cast<int>(skel.joints.size())) {
    throw SynthError("fingerFlexionAxis: joint index out of range");
  }
  const Joint& jt = skel.joints[static_cast<std::size_t>(joint)];
  bool is_finger = false;
  for (const char* f : kFingers) {
    if (jt.name.size() > 2 && jt.name.compare(2, std::string(f).size(), f) == 0) is_finger = true;
  }
  if (!is_finger || (jt.name.rfind("r_", 0) != 0 && jt.name.rfind("l_", 0) != 0)) {
    throw SynthError("fingerFlexionAxis: '" + jt.name + "' is not a finger joint");
  }
  const Side side = jt.name[0] == 'r' ? Side::Right : Side::Left;
  // Bone direction: towards the (first) child, or the end site for the last phalanx.
  glm::dvec3 bone = jt.end_site;
  for (std::size_t c = 0; c < skel.joints.size(); ++c) {
    if (skel.joints[c].parent == joint) {
      bone = skel.joints[c].offset;
      break;
    }
  }
  const glm::dvec3 axis = glm::cross(bone, restPalmNormal(side));
  const double len = glm::length(axis);
  if (!(len > 1e-12)) return side == Side::Right ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 0, -1);
  return axis / len;
}

void setHandCurl(const Skeleton& skel, Pose& pose, Side side, const FingerCurl& curl) {
  checkPose(skel, pose);
  const std::string p = sidePrefix(side);
  for (std::size_t f = 0; f < kFingers.size(); ++f) {
    const double c = curl[f];
    if (!std::isfinite(c) || c < 0.0 || c > 1.0) {
      throw SynthError(std::string("finger curl of ") + kFingers[f] + " " + std::to_string(c) +
                       " is outside [0, 1]");
    }
    for (int k = 0; k < 3; ++k) {
      const int j = requireJoint(skel, p + kFingers[f] + std::to_string(k + 1));
      pose.local[static_cast<std::size_t>(j)] =
          axisAngle(fingerFlexionAxis(skel, j), c * kMaxFlexion[f][static_cast<std::size_t>(k)]);
    }
  }
}

// Gram–Schmidt with the finger direction kept exactly: columns of the result are the hand's rest
// axes in world coordinates, i.e. R (0,-1,0) = finger_dir and R restPalmNormal(side) = the palm
// normal made perpendicular to finger_dir. A palm normal (nearly) parallel to the fingers is
// replaced by the rest palm normal, then by world +z, projected the same way.
glm::dmat3 handOrientation(Side side, const glm::dvec3& finger_dir, const glm::dvec3& palm_normal) {
  const double flen = glm::length(finger_dir);
  if (!(flen > 1e-12)) throw SynthError("handOrientation: zero finger direction");
  const glm::dvec3 fd = finger_dir / flen;
  glm::dvec3 pn;
  if (!perpendicularUnit(palm_normal, fd, pn) && !perpendicularUnit(restPalmNormal(side), fd, pn)) {
    perpendicularUnit(glm::dvec3(0.0, 0.0, 1.0), fd, pn);
  }
  const double s = side == Side::Right ? 1.0 : -1.0;  // rest palm normal = (s, 0, 0)
  glm::dmat3 r;
  r[0] = s * pn;  // image of +x
  r[1] = -fd;     // image of +y (the rest finger direction is -y)
  r[2] = glm::cross(r[0], r[1]);
  return r;
}

}  // namespace gesturelab::synth
