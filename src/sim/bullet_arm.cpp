#include "jointblocks/sim/bullet_arm.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

namespace jb {

namespace {

btVector3 to_bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Vec3 from_bt(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}
btQuaternion to_bt_quat(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

/// Bullet wants each link's frame at its centre of mass on its principal axes.
struct ComFrame {
  Pose pose;                    ///< the COM frame in the link frame F_i
  Vec3 moments = Vec3::Zero();  ///< principal moments of inertia
};

ComFrame principal_frame(const LinkInertial& link) {
  const Eigen::SelfAdjointEigenSolver<Mat3> es(link.inertia);
  ComFrame f;
  f.pose.R = es.eigenvectors();
  if (f.pose.R.determinant() < 0) f.pose.R.col(2) = -f.pose.R.col(2);
  f.pose.p = link.com;
  f.moments = es.eigenvalues();
  return f;
}

}  // namespace

struct BulletArm::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::unique_ptr<btMultiBody> body;
  std::vector<ComFrame> com_frames;
  double dt = 1e-3;
  int n = 0;

  ~Impl() {
    if (body) world.removeMultiBody(body.get());
  }
};

BulletArm::BulletArm(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BulletArm::~BulletArm() = default;

Result<std::unique_ptr<BulletArm>> BulletArm::create(const Chain& chain,
                                                     const BulletArmOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->n = chain.size();
  impl->dt = options.time_step;
  impl->world.setGravity(to_bt(options.gravity));

  // The base is fixed; its "COM frame" is F_0 itself.
  impl->body = std::make_unique<btMultiBody>(impl->n, 1.0, btVector3(1, 1, 1), /*fixedBase=*/true,
                                             /*canSleep=*/false);
  impl->body->setBaseWorldTransform(btTransform::getIdentity());
  Pose parent_com;  // COM frame of the parent link in the parent's frame F_(i-1)
  for (int i = 0; i < impl->n; ++i) {
    const JointModel& j = chain.joints[static_cast<std::size_t>(i)];
    const std::string name = static_cast<std::size_t>(i) < chain.joint_names.size()
                                 ? chain.joint_names[static_cast<std::size_t>(i)]
                                 : std::to_string(i + 1);
    ComFrame com = principal_frame(j.link);
    if (!std::isfinite(j.link.mass) || !com.moments.allFinite())
      return Error{"the link moved by joint '" + name +
                   "' has a mass or inertia that is not finite"};
    // Featherstone's articulated inertia must be invertible: a massless link (a URDF link with
    // no <inertial>) or a point mass gets a floor the controller's model does not have, orders
    // below any link a motor moves (docs/decisions.md).
    const double mass = std::max(j.link.mass, kMinSimulatedMass);
    com.moments = com.moments.cwiseMax(kMinSimulatedMoment);
    impl->com_frames.push_back(com);
    // A_i(q) = P Z(q) D; the child COM frame in the joint frame P is Z(q) G with G = D C.
    const Pose G = j.after * com.pose;
    const Mat3 rot_parent_to_this = (parent_com.R.transpose() * j.before.R * G.R).transpose();
    const Vec3 axis_in_child = G.R.transpose() * Vec3::UnitZ();
    const Vec3 parent_com_to_pivot = parent_com.R.transpose() * (j.before.p - parent_com.p);
    const Vec3 pivot_to_com = G.R.transpose() * G.p;
    if (j.is_revolute()) {
      impl->body->setupRevolute(i, mass, to_bt(com.moments), i - 1, to_bt_quat(rot_parent_to_this),
                                to_bt(axis_in_child), to_bt(parent_com_to_pivot),
                                to_bt(pivot_to_com), true);
    } else {
      impl->body->setupPrismatic(i, mass, to_bt(com.moments), i - 1, to_bt_quat(rot_parent_to_this),
                                 to_bt(axis_in_child), to_bt(parent_com_to_pivot),
                                 to_bt(pivot_to_com), true);
    }
    parent_com = com.pose;
  }
  btMultiBody& mb = *impl->body;
  mb.finalizeMultiDof();
  mb.setHasSelfCollision(false);
  mb.setLinearDamping(0.0);
  mb.setAngularDamping(0.0);
  mb.setMaxCoordinateVelocity(1e6);
  mb.setUseGyroTerm(true);
  mb.setCanSleep(false);
  impl->world.addMultiBody(impl->body.get());
  return std::unique_ptr<BulletArm>(new BulletArm(std::move(impl)));
}

int BulletArm::dof() const {
  return impl_->n;
}
double BulletArm::time_step() const {
  return impl_->dt;
}

void BulletArm::set_state(std::span<const double> q, std::span<const double> qd) {
  for (int i = 0; i < impl_->n; ++i) {
    impl_->body->setJointPos(i, q[static_cast<std::size_t>(i)]);
    impl_->body->setJointVel(i, qd[static_cast<std::size_t>(i)]);
  }
}

void BulletArm::get_state(std::span<double> q, std::span<double> qd) const {
  for (int i = 0; i < impl_->n; ++i) {
    q[static_cast<std::size_t>(i)] = impl_->body->getJointPos(i);
    qd[static_cast<std::size_t>(i)] = impl_->body->getJointVel(i);
  }
}

void BulletArm::set_torques(std::span<const double> tau) {
  for (int i = 0; i < impl_->n; ++i) {
    impl_->body->addJointTorque(i, tau[static_cast<std::size_t>(i)]);
  }
}

void BulletArm::step() {
  impl_->world.stepSimulation(impl_->dt, 0);
}

Pose BulletArm::flange_pose() const {
  const int last = impl_->n - 1;
  const ComFrame& com = impl_->com_frames.back();
  // The flange (origin and axes of F_n) in the last link's COM frame.
  const Pose flange_in_com = com.pose.inverse();
  Pose out;
  out.p = from_bt(impl_->body->localPosToWorld(last, to_bt(flange_in_com.p)));
  for (int c = 0; c < 3; ++c) {
    out.R.col(c) = from_bt(impl_->body->localDirToWorld(last, to_bt(flange_in_com.R.col(c))));
  }
  return out;
}

}  // namespace jb
