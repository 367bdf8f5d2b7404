#pragma once
/// @file
/// Standard gravity, the one value every module starts from.
namespace evoloco {

/// m/s^2, along -z of the world: the default of model.gravity (SRBD) and physics.gravity
/// (simulator), and the gravity of the controller's joint-space gravity compensation.
inline constexpr double kStandardGravity = 9.81;

}  // namespace evoloco
