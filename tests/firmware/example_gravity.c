/* The README's example, built by tests/firmware/CMakeLists.txt (add_subdirectory(generated/c)) and run
 * under QEMU by tests/test_firmware_budgets.py: a gravity-compensation step of an arm control loop.
 * read_joint_angles()/command_torque() stand in for the board's encoder and motor drivers. */
#include <stdio.h>

#include "ade_arm.h"

static unsigned tick;

static void read_joint_angles(ade_real q[4]) /* rad, document DH convention */
{
    const ade_real s = (ade_real)0.01 * (ade_real)tick++;
    q[0] = (ade_real)0.2 + s;
    q[1] = (ade_real)0.5 + s;
    q[2] = (ade_real)-0.3;
    q[3] = (ade_real)0.8 - s;
}

static void command_torque(const ade_real tau[4]) /* N*m, feed-forward added to the joint PIDs */
{
    printf("tau = % .6f % .6f % .6f % .6f N*m\n", (double)tau[0], (double)tau[1], (double)tau[2],
           (double)tau[3]);
}

/* One control-loop step: hold the arm against gravity, with the gripper's payload. */
static ade_status control_step(ade_arm arm, ade_real payload_kg)
{
    ade_real q[4], tau[4] = {0, 0, 0, 0};
    read_joint_angles(q);
    ade_status s = ade_check_limits(arm, q);          /* ADE_E_LIMITS: out of range */
    if (s == ADE_OK) {
        s = ade_gravity(arm, q, payload_kg, tau);     /* holding torque tau = dV/dq */
    }
    command_torque(tau);                              /* on error tau stays 0: no feed-forward */
    return s;
}

int main(void)
{
    int failures = 0;
    for (int i = 0; i < 5; ++i) {
        failures += control_step(ADE_LEFT, (ade_real)0.2) != ADE_OK;
    }
    printf("example_gravity: %d failed steps\n", failures);
    return failures;
}
