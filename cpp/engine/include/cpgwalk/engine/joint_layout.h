// The one definition of COMAN's actuated joint order, shared by the engine, the
// simulator, the bindings and (through them) Python.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace cpgwalk {

/// Index of each actuated joint in every joint-space vector of the project
/// (targets, gains, sensors, actions). Legs follow the IK order HipSag, HipLat,
/// HipYaw, KneeSag, AnkLat, AnkSag. Sag = pitch (y), Lat = roll (x), Yaw = z.
enum Joint : int {
  kWaistLat = 0, kWaistSag, kWaistYaw,
  kRHipSag, kRHipLat, kRHipYaw, kRKneeSag, kRAnkLat, kRAnkSag,
  kLHipSag, kLHipLat, kLHipYaw, kLKneeSag, kLAnkLat, kLAnkSag,
  kRShSag, kRShLat, kRShYaw, kRElbj,
  kLShSag, kLShLat, kLShYaw, kLElbj,
  kNumJoints
};

inline constexpr std::size_t kJointCount = kNumJoints;

/// URDF joint names, in `Joint` order.
inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "WaistLat", "WaistSag", "WaistYaw",
    "RHipSag", "RHipLat", "RHipYaw", "RKneeSag", "RAnkLat", "RAnkSag",
    "LHipSag", "LHipLat", "LHipYaw", "LKneeSag", "LAnkLat", "LAnkSag",
    "RShSag", "RShLat", "RShYaw", "RElbj",
    "LShSag", "LShLat", "LShYaw", "LElbj"};

/// First joint of each leg; the six leg joints follow in IK order.
inline constexpr int kRightLegFirst = kRHipSag;
inline constexpr int kLeftLegFirst = kLHipSag;
inline constexpr int kLegJointCount = 6;

/// True for the joints whose links may collide with the other leg.
constexpr bool is_leg_joint(int j) { return j >= kRHipSag && j <= kLAnkSag; }
constexpr bool is_right_leg_joint(int j) { return j >= kRHipSag && j <= kRAnkSag; }
constexpr bool is_left_leg_joint(int j) { return j >= kLHipSag && j <= kLAnkSag; }
constexpr bool is_arm_joint(int j) { return j >= kRShSag; }

/// The sagittal mirror (y -> -y) of a joint vector: mirrored[i] = sign[i] * q[source[i]].
/// Left and right swap; joints about x (Lat, roll) and z (Yaw) change sign, joints about
/// y (Sag, pitch) keep it. WaistLat's axis is (0.94, 0, 0.34): both of its components
/// flip under the mirror, so its angle flips too.
struct JointMirror {
  std::array<int, kJointCount> source;
  std::array<double, kJointCount> sign;
};

inline constexpr JointMirror kJointMirror = {
    {kWaistLat, kWaistSag, kWaistYaw,
     kLHipSag, kLHipLat, kLHipYaw, kLKneeSag, kLAnkLat, kLAnkSag,
     kRHipSag, kRHipLat, kRHipYaw, kRKneeSag, kRAnkLat, kRAnkSag,
     kLShSag, kLShLat, kLShYaw, kLElbj,
     kRShSag, kRShLat, kRShYaw, kRElbj},
    {-1, 1, -1,
     1, -1, -1, 1, -1, 1,
     1, -1, -1, 1, -1, 1,
     1, -1, -1, 1,
     1, -1, -1, 1}};

}  // namespace cpgwalk
