#pragma once
// Relative kinematics of two cooperating arms (thesis section 4.1).
#include "core/kinematics/chain.h"

namespace dal {

enum class Wrench;

/// Relative pose of B's end-effector in A's end-effector frame A_e:
/// P_R = R_Ae^T (p_Be - p_Ae), R_R = R_Ae^T R_Be.
Pose relativePose(const ChainData& A, const ChainData& B);

/// Relative Jacobian (4.7): J_R = [ -psi Omega_A J_A ,  Omega_B J_B ] with
/// Omega = blkdiag(R_Ae^T, R_Ae^T) (both chains' Jacobians are in the world frame) and
/// psi = [I, -S(P_R); 0, I] (4.8); with Wrench::Identity psi is replaced by I.
/// Rows: planar [x y theta] (3), spatial [v; omega] (6). J_R is rows x (nA + nB).
/// (Erratum: (4.6) writes J_R^+ and the size n_ab x r_ab; J_R itself is r_ab x n_ab.)
void relativeJacobian(Space space, const ChainData& A, const ChainData& B, Wrench wrench,
                      MatTN& J_R);

/// Pose error e = x_d - x (4.10) in A_e: position difference, and the rotation vector of
/// R_d R^T for orientation (planar: the wrapped angle difference).
void poseError(Space space, const Pose& desired, const Pose& actual, VecT& e);

/// Task rows of a 6-row twist Jacobian (planar: vx, vy, wz; spatial: all). With
/// orientation=false only the position rows are taken.
void taskRows(Space space, const Jac6& J, bool orientation, MatTN& out, int col0, int ncols_total);

/// Rotation of a rotation vector (axis times angle, rad); the identity for the zero vector.
Mat3 rotationFromVector(const Vec3& rv);

}  // namespace dal
