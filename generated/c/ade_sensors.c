/*
 * ade_sensors.c -- conversions between the ADE arms' sensor readings and the library's conventions.
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_sensors.c.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * The formulas and signs are stated in ade_arm.h ("Sensor conventions"); the numbers are the
 * [sensors] table of the model data. No state: constant tables only.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#else
#define ADE_R(x) x
#endif

/* One arm's sensor data: q = position_sign * sensor + position_offset (rad);
 * tau = torque_gain * (raw - torque_offset) with torque_gain = torque_sign * N*m per unit. */
typedef struct {
    ade_real position_sign[4];
    ade_real position_offset[4];
    ade_real torque_gain[4];
    ade_real torque_offset[4];
} ade_sensor_data;

static const ade_sensor_data SENSOR_DATA[2] = {
    {   /* ADE_LEFT */
        { ADE_R(1.0), ADE_R(-1.0), ADE_R(1.0), ADE_R(1.0) },
        { ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0) },
        { ADE_R(0.00086029), ADE_R(0.00086029), ADE_R(-0.000546185), ADE_R(0.000546185) },
        { ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0) },
    },
    {   /* ADE_RIGHT */
        { ADE_R(1.0), ADE_R(-1.0), ADE_R(-1.0), ADE_R(1.0) },
        { ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0) },
        { ADE_R(0.00086029), ADE_R(0.00086029), ADE_R(0.000546185), ADE_R(0.000546185) },
        { ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0) },
    },
};

static int sensor_args_ok(ade_arm arm, const ade_real *in, const ade_real *out)
{
    return (arm == ADE_LEFT || arm == ADE_RIGHT) && in != NULL && out != NULL;
}

static int finite4(const ade_real v[4])
{
    int i;
    for (i = 0; i < 4; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* Checks the input, then writes tmp to out only if every entry is finite. */
static ade_status commit4(const ade_real in[4], const ade_real tmp[4], ade_real out[4])
{
    int i;
    if (!finite4(in) || !finite4(tmp)) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        out[i] = tmp[i];
    }
    return ADE_OK;
}

ade_status ade_sensor_to_q(ade_arm arm, const ade_real sensor_rad[4], ade_real q[4])
{
    ade_real tmp[4];
    int i;
    if (!sensor_args_ok(arm, sensor_rad, q)) {
        return ADE_E_ARG;
    }
    for (i = 0; i < 4; ++i) {
        tmp[i] = sensor_rad[i] * SENSOR_DATA[arm].position_sign[i] + SENSOR_DATA[arm].position_offset[i];
    }
    return commit4(sensor_rad, tmp, q);
}

ade_status ade_q_to_sensor(ade_arm arm, const ade_real q[4], ade_real sensor_rad[4])
{
    ade_real tmp[4];
    int i;
    if (!sensor_args_ok(arm, q, sensor_rad)) {
        return ADE_E_ARG;
    }
    for (i = 0; i < 4; ++i) {
        tmp[i] = (q[i] - SENSOR_DATA[arm].position_offset[i]) * SENSOR_DATA[arm].position_sign[i];
    }
    return commit4(q, tmp, sensor_rad);
}

ade_status ade_sensor_to_torque(ade_arm arm, const ade_real raw[4], ade_real tau[4])
{
    ade_real tmp[4];
    int i;
    if (!sensor_args_ok(arm, raw, tau)) {
        return ADE_E_ARG;
    }
    for (i = 0; i < 4; ++i) {
        tmp[i] = (raw[i] - SENSOR_DATA[arm].torque_offset[i]) * SENSOR_DATA[arm].torque_gain[i];
    }
    return commit4(raw, tmp, tau);
}

ade_status ade_torque_to_sensor(ade_arm arm, const ade_real tau[4], ade_real raw[4])
{
    ade_real tmp[4];
    int i;
    if (!sensor_args_ok(arm, tau, raw)) {
        return ADE_E_ARG;
    }
    for (i = 0; i < 4; ++i) {
        tmp[i] = tau[i] / SENSOR_DATA[arm].torque_gain[i] + SENSOR_DATA[arm].torque_offset[i];
    }
    return commit4(tau, tmp, raw);
}
