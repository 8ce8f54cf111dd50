#pragma once
/**
 * @file input_limits.h
 * @brief How many periods of each lockstep input a participant keeps, and the bounds of a sane
 *        nominal reference: one definition for every host (the nodes and aerial_phri_batch), so a
 *        node and the batch runner cannot drift apart (they were copied by hand before).
 */
#include <cstddef>

namespace aerial_phri {
namespace lockstep {

/// Controller: periods of reference, reference/nominal, wrench/estimate and haptic input kept to
/// pick "the newest stamped before t_k" (a source answers t_{k-1}; a few spare periods absorb a
/// late delivery).
constexpr size_t kControllerInputDepth = 8;
/// Admittance: periods of reference/nominal, wrench/estimate and controller/state kept (deeper:
/// the controller's state arrives a period later than the rest).
constexpr size_t kAdmittanceInputDepth = 16;
/// The admittance refuses a reference/nominal farther than this from the origin (m, world) or
/// faster than this (m/s): a corrupt message, never a trajectory.
constexpr double kNominalMaxPosition = 1.0e3;
constexpr double kNominalMaxSpeed = 100.0;

}  // namespace lockstep
}  // namespace aerial_phri
