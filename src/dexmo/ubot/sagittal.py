r"""Sagittal closed-chain kinematics of the push-up (Fig. 3, Sec. III-A). Pure NumPy.

Conventions (sagittal plane, :math:`x` forward, :math:`z` up, origin at the wheel axle). An
absolute direction :math:`\beta` is measured from straight up, positive tipping forward, with unit
vector :math:`u(\beta) = (\sin\beta, \cos\beta)`:

* body axis (axle :math:`O` to shoulder :math:`A`, length :math:`l_1`): :math:`\beta = \theta_1`,
  the body attitude relative to vertical (0 upright, :math:`\pi/2` prone);
* upper arm (:math:`A` to elbow :math:`E`, :math:`l_2`): :math:`\beta = \theta_1 + \theta_2`;
* forelimb (:math:`E` to endpoint :math:`P`, :math:`l_3`):
  :math:`\beta = \theta_1+\theta_2+\theta_3`;
* forelimb attitude to the ground :math:`\theta_4 = 3\pi/2 - (\theta_1+\theta_2+\theta_3)`, so that
  the paper's :math:`\epsilon_1 = \pi/2 - \theta_4 = \theta_1+\theta_2+\theta_3-\pi` and a
  vertical forelimb (pointing down) has :math:`\theta_4 = \pi/2`.

**Closed chain.** With the wheel and the endpoint on the floor the endpoint centre sits at height
:math:`-h` below the axle, :math:`h = r_{wheel} - r_{knuckle}`:

.. math:: F(\theta) = l_1\cos\theta_1 + l_2\cos(\theta_1+\theta_2)
          + l_3\cos(\theta_1+\theta_2+\theta_3) + h = 0.

Writing it as :math:`a\cos\theta_1 - b\sin\theta_1 = -h` with :math:`a = l_1 + l_2\cos\theta_2 +
l_3\cos(\theta_2+\theta_3)`, :math:`b = l_2\sin\theta_2 + l_3\sin(\theta_2+\theta_3)`, i.e.
:math:`R\cos(\theta_1+\delta) = -h` (:math:`R = \sqrt{a^2+b^2}`, :math:`\delta =
\operatorname{atan2}(b, a)`), the branch with the endpoint in front of the axle is
:math:`\theta_1 = \arccos(-h/R) - \delta`. Then :math:`l_4 = P_x` (endpoint contact to axle).

**Derivatives** by the implicit-function theorem, :math:`\partial\theta_1/\partial\theta_j =
-F_{\theta_j}/F_{\theta_1}`. Since :math:`\partial z/\partial\beta` of a link is minus its
:math:`x` extent, :math:`F_{\theta_1} = -P_x`, :math:`F_{\theta_2} = -(P_x - A_x)`,
:math:`F_{\theta_3} = -(P_x - E_x)`, hence

.. math:: \frac{\partial\theta_1}{\partial\theta_2} = -\frac{P_x - A_x}{l_4},\qquad
          \frac{\partial\theta_1}{\partial\theta_3} = -\frac{P_x - E_x}{l_4}.

Likewise :math:`\partial l_4/\partial\theta_j = \partial P_x/\partial\theta_j + P_z\,
\partial\theta_1/\partial\theta_j` with :math:`\partial P_x/\partial\theta_2 = P_z - A_z`,
:math:`\partial P_x/\partial\theta_3 = P_z - E_z` and :math:`P_z = -h`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters


class ClosedChainError(ValueError):
    """The arm cannot reach the floor (or only behind the axle) for the given joint angles."""


@dataclass(frozen=True)
class SagittalPose:
    """The closed-chain configuration for given shoulder and elbow angles (Fig. 3)."""

    theta1: float
    theta2: float
    theta3: float
    theta4: float
    l4: float
    dtheta1_dtheta2: float
    dtheta1_dtheta3: float
    dl4_dtheta2: float
    dl4_dtheta3: float
    shoulder: tuple[float, float]
    elbow: tuple[float, float]
    endpoint: tuple[float, float]

    @property
    def forelimb_error(self) -> float:
        r""":math:`\epsilon_1 = \theta_1+\theta_2+\theta_3-\pi` (Sec. III-A)."""
        return self.theta1 + self.theta2 + self.theta3 - math.pi


def forelimb_attitude(theta1: float, theta2: float, theta3: float) -> float:
    r""":math:`\theta_4 = 3\pi/2 - (\theta_1+\theta_2+\theta_3)`."""
    return 1.5 * math.pi - (theta1 + theta2 + theta3)


def open_chain(
    theta1: float, theta2: float, theta3: float, params: UBotParameters = DEFAULT_PARAMETERS
) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
    """Shoulder, elbow and endpoint positions (x, z) relative to the axle."""
    b1, b2, b3 = theta1, theta1 + theta2, theta1 + theta2 + theta3
    ax, az = params.l1 * math.sin(b1), params.l1 * math.cos(b1)
    ex, ez = ax + params.l2 * math.sin(b2), az + params.l2 * math.cos(b2)
    px, pz = ex + params.l3 * math.sin(b3), ez + params.l3 * math.cos(b3)
    return (ax, az), (ex, ez), (px, pz)


def closed_chain(
    theta2: float, theta3: float, params: UBotParameters = DEFAULT_PARAMETERS
) -> SagittalPose:
    """Solve the closed chain for :math:`\\theta_1, \\theta_4, l_4` and their derivatives."""
    h = params.knuckle_drop
    a = params.l1 + params.l2 * math.cos(theta2) + params.l3 * math.cos(theta2 + theta3)
    b = params.l2 * math.sin(theta2) + params.l3 * math.sin(theta2 + theta3)
    radius = math.hypot(a, b)
    if radius < h:
        raise ClosedChainError(
            f"endpoint cannot reach the floor: theta2={theta2:.4f}, theta3={theta3:.4f} put it "
            f"{radius:.4f} m from the axle, the floor is {h:.4f} m below"
        )
    theta1 = math.acos(-h / radius) - math.atan2(b, a)
    (ax, az), (ex, ez), (px, pz) = open_chain(theta1, theta2, theta3, params)
    if px <= 1e-6:
        raise ClosedChainError(
            f"endpoint is not in front of the axle (l4={px:.4f} m) for theta2={theta2:.4f}, "
            f"theta3={theta3:.4f}"
        )
    l4 = px
    d1_d2 = -(px - ax) / l4
    d1_d3 = -(px - ex) / l4
    dl4_d2 = (pz - az) + pz * d1_d2
    dl4_d3 = (pz - ez) + pz * d1_d3
    return SagittalPose(
        theta1=theta1,
        theta2=theta2,
        theta3=theta3,
        theta4=forelimb_attitude(theta1, theta2, theta3),
        l4=l4,
        dtheta1_dtheta2=d1_d2,
        dtheta1_dtheta3=d1_d3,
        dl4_dtheta2=dl4_d2,
        dl4_dtheta3=dl4_d3,
        shoulder=(ax, az),
        elbow=(ex, ez),
        endpoint=(px, pz),
    )


def arm_angles_for(
    theta1: float, theta4: float = math.pi / 2, params: UBotParameters = DEFAULT_PARAMETERS
) -> tuple[float, float]:
    r"""Inverse problem: :math:`(\theta_2, \theta_3)` that put the body at attitude
    :math:`\theta_1` with forelimb attitude :math:`\theta_4` and the endpoint on the floor.

    The forelimb direction is fixed by :math:`\theta_4`; the elbow must then sit at height
    :math:`-h - l_3\cos\beta_3`, which fixes the upper-arm direction (the forward branch).
    """
    beta3 = 1.5 * math.pi - theta4
    az = params.l1 * math.cos(theta1)
    elbow_z = -params.knuckle_drop - params.l3 * math.cos(beta3)
    cos_b2 = (elbow_z - az) / params.l2
    if abs(cos_b2) > 1.0:
        raise ClosedChainError(
            f"no arm configuration reaches the floor at theta1={theta1:.4f} with "
            f"theta4={theta4:.4f} (needs cos(beta2)={cos_b2:.3f})"
        )
    beta2 = math.acos(cos_b2)
    theta2 = beta2 - theta1
    theta3 = beta3 - beta2
    return theta2, theta3
