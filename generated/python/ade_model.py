"""ade_model.py -- the ADE arms' numeric model as straight-line Python (fk, where, jacobians, gravity, pointing).

GENERATED FILE -- do not edit. Regenerate with `derive all` (derive/emit/numpy_code.py).
Model data (derive/model/data/model.toml) sha256: ebaefc23cfe5b312d2d2f5c89bc836944f0d140ca80da9a9e72098f93368a729

Every function takes its inputs and a math namespace m (NumPy-like: sin, cos, atan2, acos, sqrt, pi;
or casadi) and returns the entries of its matrix row-major (SHAPES). q = (theta1..theta4) in rad,
lengths in m, torques in N*m (holding torque tau = dV/dq), payload in kg, target in m (base frame).
"""

MODEL_SHA256 = 'ebaefc23cfe5b312d2d2f5c89bc836944f0d140ca80da9a9e72098f93368a729'
GENERATOR_VERSION = 'python-1'
SHAPES = {'fk': (4, 4), 'where': (4, 4), 'jacobian_base': (6, 4), 'jacobian_tool': (6, 4), 'gravity': (4, 1), 'point1': (2, 1), 'point2': (2, 1), 'simplified_ik': (4, 4)}


def fk_left(q, m):
    """fk of the left arm: 4x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta4)
    x1 = m.sin(theta1)
    x2 = m.sin(theta3)
    x3 = x1*x2
    x4 = m.sin(theta4)
    x5 = m.cos(theta1)
    x6 = m.sin(theta2)
    x7 = x5*x6
    x8 = m.cos(theta2)
    x9 = m.cos(theta3)
    x10 = x5*x9
    x11 = x4*x8
    x12 = x1*x9
    x13 = x2*x5
    x14 = x13*x8
    x15 = 0.0127*x8
    x16 = x1*x6
    x17 = x0*x8
    x18 = x6*x9
    x19 = x2*x6
    return (-x0*x3 + x0*x5*x8*x9 - x4*x7, -x0*x7 + x1*x2*x4 - x10*x11, -x12 - x14, -0.09471141*x1 - x10*x15 + 0.031115*x12 + 0.031115*x14 + 0.0127*x3 - 0.31623*x7, x0*x13 + x12*x17 - x16*x4, -x0*x16 - x11*x12 - x13*x4, -x3*x8 + x5*x9, 0.031115*x1*x2*x8 - 0.031115*x10 - x12*x15 - 0.0127*x13 - 0.31623*x16 + 0.09471141*x5, -x0*x18 - x11, -x17 + x18*x4, x19, -0.031115*x19 + 0.0127*x6*x9 - 0.31623*x8, 0, 0, 0, 1,)


def where_left(q, m):
    """where of the left arm: 4x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta4)
    x1 = m.cos(theta1)
    x2 = m.sin(theta2)
    x3 = x1*x2
    x4 = x0*x3
    x5 = m.sin(theta1)
    x6 = m.sin(theta3)
    x7 = m.sin(theta4)
    x8 = m.cos(theta3)
    x9 = x1*x8
    x10 = m.cos(theta2)
    x11 = x10*x7
    x12 = x11*x9
    x13 = x5*x8
    x14 = x1*x6
    x15 = x5*x6
    x16 = 0.0127*x10
    x17 = x2*x5
    x18 = x0*x17
    x19 = x14*x7
    x20 = x11*x13
    x21 = x0*x10
    x22 = x2*x8
    x23 = x2*x6
    return (-x12 - x4 + x5*x6*x7, -x10*x14 - x13, x0*x1*x10*x8 - x0*x15 - x3*x7, 0.023138*x1*x10*x6 - 0.2686564*x12 - x16*x9 - 0.31623*x3 - 0.2686564*x4 + 0.2686564*x5*x6*x7 + 0.0127*x5*x6 + 0.023138*x5*x8 - 0.09471141*x5, -x18 - x19 - x20, x1*x8 - x10*x15, x0*x14 + x13*x21 - x17*x7, 0.09471141*x1 + 0.023138*x10*x5*x6 - x13*x16 - 0.0127*x14 - 0.31623*x17 - 0.2686564*x18 - 0.2686564*x19 - 0.2686564*x20 - 0.023138*x9, -x21 + x22*x7, x23, -x0*x22 - x11, -0.31623*x10 + 0.2686564*x2*x7*x8 + 0.0127*x2*x8 - 0.2686564*x21 - 0.023138*x23, 0, 0, 0, 1,)


def jacobian_base_left(q, m):
    """jacobian_base of the left arm: 6x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta1)
    x1 = m.sin(theta1)
    x2 = m.sin(theta2)
    x3 = 0.31623*x2
    x4 = m.sin(theta3)
    x5 = 0.0127*x4
    x6 = x0*x5
    x7 = m.cos(theta3)
    x8 = x0*x7
    x9 = 0.023138*x8
    x10 = x1*x2
    x11 = 0.2686564*m.cos(theta4)
    x12 = m.cos(theta2)
    x13 = 0.023138*x4
    x14 = x1*x13
    x15 = x1*x7
    x16 = 0.0127*x15
    x17 = m.sin(theta4)
    x18 = 0.2686564*x17
    x19 = x12*x18
    x20 = 0.31623*x12
    x21 = x0*x2
    x22 = x11*x12
    x23 = x19*x4
    x24 = x11*x4
    x25 = 0.0127*x8
    x26 = x11*x2
    x27 = x2*x4
    x28 = x12*x4
    return (x0*x18*x4 - 0.09471141*x0 + x1*x3 + x10*x11 - x12*x14 + x12*x16 + x15*x19 + x6 + x9, 0.2686564*x0*x17*x2*x7 + 0.0127*x0*x2*x7 - x0*x20 - x0*x22 - x13*x21, x0*x23 + x12*x6 + x12*x9 - x14 + x15*x18 + x16, x1*x24 + x18*x21 - x22*x8, 0.023138*x0*x12*x4 - x0*x3 + 0.2686564*x1*x17*x4 + 0.0127*x1*x4 + 0.023138*x1*x7 - 0.09471141*x1 - x11*x21 - x12*x25 - x19*x8, 0.2686564*x1*x17*x2*x7 + 0.0127*x1*x2*x7 - x1*x20 - x1*x22 - x10*x13, x0*x13 + x1*x12*x5 + x1*x23 + 0.023138*x12*x15 - x18*x8 - x25, -x0*x24 + 0.2686564*x1*x17*x2 - x15*x22, 0, -x12*x13 + 0.0127*x12*x7 + x19*x7 + x26 + x3, -x18*x27 - 0.023138*x2*x7 - 0.0127*x27, x19 + x26*x7, 0, -x1, x21, -x0*x28 - x15, 0, x0, x10, x0*x7 - x1*x28, 1, 0, x12, x27,)


def jacobian_tool_left(q, m):
    """jacobian_tool of the left arm: 6x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta2)
    x1 = m.cos(theta4)
    x2 = x0*x1
    x3 = m.sin(theta4)
    x4 = m.sin(theta2)
    x5 = m.cos(theta3)
    x6 = x4*x5
    x7 = m.sin(theta3)
    x8 = x3*x7
    x9 = x4*x7
    x10 = x0*x3
    x11 = x1*x7
    x12 = x4*x8
    x13 = x1*x9
    x14 = 0.023138*x1
    x15 = 0.09471141*x5
    x16 = 0.31623*x5
    x17 = 0.0127*x5
    x18 = 0.023138*x3
    x19 = 0.2686564*x5
    return (-x2 + x3*x6, -x8, -x1, 0, x9, x5, 0, 1, -x1*x6 - x10, x11, -x3, 0, 0.09471141*x1*x4 + x10*x15 - 0.023138*x10 + 0.31623*x12 - 0.0127*x13 - x14*x6, -x1*x17 + 0.023138*x11 + x16*x3, -x18, 0.0, 0.09471141*x0*x7 - 0.0127*x0 - x1*x19*x4 - 0.2686564*x10 - 0.31623*x6, 0.2686564*x11 + 0.31623*x7, -0.2686564*x3 - 0.0127, 0, 0.023138*x0*x1 - 0.0127*x12 - 0.31623*x13 - x15*x2 - x18*x6 + 0.09471141*x3*x4 - 0.2686564*x9, -x1*x16 - x17*x3 - x19 + 0.023138*x3*x7, x14, -0.2686564,)


def gravity_left(q, payload_kg, m):
    """gravity of the left arm: 4x1 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    m_payload = payload_kg
    x0 = m.sin(theta2)
    x1 = m.cos(theta2)
    x2 = m_payload*x0
    x3 = m.sin(theta4)
    x4 = 0.01726794274691388*x0*x3
    x5 = m.cos(theta4)
    x6 = 2.795379736384097*x0
    x7 = x5*x6
    x8 = m.sin(theta3)
    x9 = x1*x8
    x10 = m.cos(theta3)
    x11 = x1*x10
    x12 = 2.6355192840000004*x2
    x13 = x12*x5
    x14 = m_payload*x11
    x15 = 2.795379736384097*x3
    x16 = 0.01726794274691388*x5
    x17 = 2.6355192840000004*x3
    x18 = x3*x8
    return (0, -0.22698378000000002*m_payload*x9 + 12.842231801383068*x0 + 0.1199260967856521*x1 + x11*x15 - x11*x16 + 0.6502537427010116*x11 + x13 + x14*x17 + 0.124587*x14 + 3.1022163000000003*x2 + x4 + x7 - 0.24862073086542558*x9, -0.24862073086542558*x0*x10 + 0.01726794274691388*x0*x5*x8 - 0.6502537427010116*x0*x8 - 0.22698378000000002*x10*x2 - x12*x18 - x18*x6 - 0.124587*x2*x8, m_payload*x1*x17 + x1*x15 - x1*x16 + x10*x13 + x10*x4 + x10*x7,)


def point1_left(target, m):
    """point1 of the left arm: 2x1 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = x_a**2 + y_a**2
    x1 = m.acos(0.09471141/m.sqrt(x0)) - m.atan2(x_a, y_a)
    return (m.atan2(m.sin(x1), m.cos(x1)), m.atan2(-m.sqrt(x0 - 0.008970251184188099), -z_a),)


def point2_left(target, m):
    """point2 of the left arm: 2x1 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = x_a**2 + y_a**2
    x1 = m.acos(0.09471141/m.sqrt(x0)) + m.atan2(x_a, y_a)
    return (m.atan2(-m.sin(x1), m.cos(x1)), m.atan2(m.sqrt(x0 - 0.008970251184188099), -z_a),)


def simplified_ik_left(target, m):
    """simplified_ik of the left arm: 4x4 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = m.atan2(x_a, y_a)
    x1 = x_a**2 + y_a**2
    x2 = m.acos(m.fmax(-1, m.fmin(1, 0.09471141/m.sqrt(x1))))
    x3 = -x0 + x2
    x4 = m.sin(x3)
    x5 = m.cos(x3)
    x6 = m.atan2(x4, x5)
    x7 = m.sqrt(x1 - 0.008970251184188099)
    x8 = -z_a
    x9 = m.atan2(-x7, x8)
    x10 = z_a**2
    x11 = 0.09471141/m.sqrt(x4**2 + x5**2)
    x12 = (x11*x4 + x_a)**2
    x13 = (-x11*x5 + y_a)**2
    x14 = x10 + x12 + x13
    x15 = m.acos(m.fmax(-1, m.fmin(1, 1.5811276602472883*(x14 + 0.027825151639039994)/m.sqrt(x14))))
    x16 = -m.pi
    x17 = 5.88531544473643*x10 - 1.0133199249782947
    x18 = x16 + m.acos(m.fmax(-1, m.fmin(1, -5.88531544473643*x12 - 5.88531544473643*x13 - x17)))
    x19 = x0 + x2
    x20 = m.sin(x19)
    x21 = m.cos(x19)
    x22 = m.atan2(-x20, x21)
    x23 = m.atan2(x7, x8)
    x24 = 0.09471141/m.sqrt(x20**2 + x21**2)
    x25 = (-x20*x24 + x_a)**2
    x26 = (-x21*x24 + y_a)**2
    x27 = x10 + x25 + x26
    x28 = m.acos(m.fmax(-1, m.fmin(1, 1.5811276602472883*(x27 + 0.027825151639039994)/m.sqrt(x27))))
    x29 = x16 + m.acos(m.fmax(-1, m.fmin(1, -x17 - 5.88531544473643*x25 - 5.88531544473643*x26)))
    return (x6, -x15 + x9, 0, -x18, x6, x15 + x9, 0, x18, x22, x23 - x28, 0, -x29, x22, x23 + x28, 0, x29,)


def fk_right(q, m):
    """fk of the right arm: 4x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta4)
    x1 = m.sin(theta1)
    x2 = m.sin(theta3)
    x3 = x1*x2
    x4 = m.sin(theta4)
    x5 = m.cos(theta1)
    x6 = m.sin(theta2)
    x7 = x5*x6
    x8 = m.cos(theta2)
    x9 = m.cos(theta3)
    x10 = x5*x9
    x11 = x4*x8
    x12 = x1*x9
    x13 = x2*x5
    x14 = x13*x8
    x15 = 0.0127*x8
    x16 = x1*x6
    x17 = x0*x8
    x18 = x3*x8
    x19 = x6*x9
    x20 = x2*x6
    return (-x0*x3 + x0*x5*x8*x9 - x4*x7, -x0*x7 + x1*x2*x4 - x10*x11, -x12 - x14, 0.0127*x1*x2 + 0.09471141*x1 - x10*x15 - 0.031115*x12 - 0.031115*x14 - 0.31623*x7, x0*x13 + x12*x17 - x16*x4, -x0*x16 - x11*x12 - x13*x4, -x18 + x5*x9, -x12*x15 - 0.0127*x13 - 0.31623*x16 - 0.031115*x18 + 0.031115*x5*x9 - 0.09471141*x5, -x0*x19 - x11, -x17 + x19*x4, x20, 0.0127*x19 + 0.031115*x20 - 0.31623*x8, 0, 0, 0, 1,)


def where_right(q, m):
    """where of the right arm: 4x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta4)
    x1 = m.cos(theta1)
    x2 = m.sin(theta2)
    x3 = x1*x2
    x4 = x0*x3
    x5 = m.sin(theta1)
    x6 = m.sin(theta3)
    x7 = m.sin(theta4)
    x8 = m.cos(theta3)
    x9 = x1*x8
    x10 = m.cos(theta2)
    x11 = x10*x7
    x12 = x11*x9
    x13 = x5*x8
    x14 = x1*x6
    x15 = x10*x14
    x16 = x5*x6
    x17 = 0.0127*x10
    x18 = x2*x5
    x19 = x0*x18
    x20 = x14*x7
    x21 = x11*x13
    x22 = x10*x16
    x23 = x0*x10
    x24 = x2*x8
    x25 = x24*x7
    x26 = x2*x6
    return (-x12 - x4 + x5*x6*x7, -x13 - x15, x0*x1*x10*x8 - x0*x16 - x3*x7, -0.2686564*x12 - 0.023138*x13 - 0.023138*x15 - x17*x9 - 0.31623*x3 - 0.2686564*x4 + 0.2686564*x5*x6*x7 + 0.0127*x5*x6 + 0.09471141*x5, -x19 - x20 - x21, x1*x8 - x22, x0*x14 + x13*x23 - x18*x7, 0.023138*x1*x8 - 0.09471141*x1 - x13*x17 - 0.0127*x14 - 0.31623*x18 - 0.2686564*x19 - 0.2686564*x20 - 0.2686564*x21 - 0.023138*x22, -x23 + x25, x26, -x0*x24 - x11, -0.31623*x10 - 0.2686564*x23 + 0.0127*x24 + 0.2686564*x25 + 0.023138*x26, 0, 0, 0, 1,)


def jacobian_base_right(q, m):
    """jacobian_base of the right arm: 6x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta1)
    x1 = m.sin(theta1)
    x2 = m.sin(theta2)
    x3 = 0.31623*x2
    x4 = m.sin(theta3)
    x5 = 0.0127*x0*x4
    x6 = m.cos(theta3)
    x7 = x0*x6
    x8 = 0.023138*x7
    x9 = x1*x2
    x10 = 0.2686564*m.cos(theta4)
    x11 = m.cos(theta2)
    x12 = 0.023138*x4
    x13 = x1*x12
    x14 = x1*x6
    x15 = 0.0127*x14
    x16 = m.sin(theta4)
    x17 = 0.2686564*x16
    x18 = x11*x17
    x19 = 0.31623*x11
    x20 = x0*x2
    x21 = 0.0127*x6
    x22 = x10*x11
    x23 = x17*x20
    x24 = x14*x17
    x25 = x10*x4
    x26 = 0.023138*x14
    x27 = x0*x12
    x28 = 0.0127*x7
    x29 = x10*x2
    x30 = x2*x4
    x31 = x11*x4
    return (x0*x17*x4 + 0.09471141*x0 + x1*x3 + x10*x9 + x11*x13 + x11*x15 + x14*x18 + x5 - x8, -x0*x19 - x0*x22 + x12*x20 + x20*x21 + x23*x6, x0*x18*x4 + x11*x5 - x11*x8 + x13 + x15 + x24, x1*x25 - x22*x7 + x23, -x0*x3 + 0.2686564*x1*x16*x4 + 0.0127*x1*x4 + 0.09471141*x1 - x10*x20 - x11*x27 - x11*x28 - x18*x7 - x26, -x1*x19 - x1*x22 + x12*x9 + x15*x2 + x2*x24, 0.2686564*x1*x11*x16*x4 + 0.0127*x1*x11*x4 - x11*x26 - x17*x7 - x27 - x28, -x0*x25 + 0.2686564*x1*x16*x2 - x14*x22, 0, x11*x12 + x11*x21 + x18*x6 + x29 + x3, -x17*x30 + 0.023138*x2*x6 - 0.0127*x30, x18 + x29*x6, 0, -x1, x20, -x0*x31 - x14, 0, x0, x9, x0*x6 - x1*x31, 1, 0, x11, x30,)


def jacobian_tool_right(q, m):
    """jacobian_tool of the right arm: 6x4 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    x0 = m.cos(theta2)
    x1 = m.cos(theta4)
    x2 = x0*x1
    x3 = m.sin(theta4)
    x4 = m.sin(theta2)
    x5 = m.cos(theta3)
    x6 = x4*x5
    x7 = m.sin(theta3)
    x8 = x3*x7
    x9 = x4*x7
    x10 = x0*x3
    x11 = x1*x7
    x12 = 0.09471141*x4
    x13 = x4*x8
    x14 = x1*x9
    x15 = 0.023138*x1
    x16 = 0.0127*x5
    x17 = 0.2686564*x5
    return (-x2 + x3*x6, -x8, -x1, 0, x9, x5, 0, 1, -x1*x6 - x10, x11, -x3, 0, -x1*x12 - 0.09471141*x10*x5 + 0.023138*x10 + 0.31623*x13 - 0.0127*x14 + x15*x6, -x1*x16 - 0.023138*x11 + 0.31623*x3*x5, 0.023138*x3, 0.0, -0.09471141*x0*x7 - 0.0127*x0 - x1*x17*x4 - 0.2686564*x10 - 0.31623*x6, 0.2686564*x11 + 0.31623*x7, -0.2686564*x3 - 0.0127, 0, 0.09471141*x0*x1*x5 - x12*x3 - 0.0127*x13 - 0.31623*x14 - 0.023138*x2 + 0.023138*x3*x4*x5 - 0.2686564*x9, -0.31623*x1*x5 - x16*x3 - x17 - 0.023138*x8, -x15, -0.2686564,)


def gravity_right(q, payload_kg, m):
    """gravity of the right arm: 4x1 entries, row-major."""
    theta1 = q[0]
    theta2 = q[1]
    theta3 = q[2]
    theta4 = q[3]
    m_payload = payload_kg
    x0 = m.sin(theta2)
    x1 = m.cos(theta2)
    x2 = m_payload*x0
    x3 = m.sin(theta4)
    x4 = 0.01726794274691388*x0*x3
    x5 = m.cos(theta4)
    x6 = 2.795379736384097*x0
    x7 = x5*x6
    x8 = m.sin(theta3)
    x9 = x1*x8
    x10 = m.cos(theta3)
    x11 = x1*x10
    x12 = 2.6355192840000004*x2
    x13 = x12*x5
    x14 = m_payload*x11
    x15 = 2.795379736384097*x3
    x16 = 0.01726794274691388*x5
    x17 = 2.6355192840000004*x3
    x18 = x3*x8
    return (0, 0.22698378000000002*m_payload*x9 + 12.842231801383068*x0 + 0.1199260967856521*x1 + x11*x15 - x11*x16 + 0.6502537427010116*x11 + x13 + x14*x17 + 0.124587*x14 + 3.1022163000000003*x2 + x4 + x7 + 0.24862073086542555*x9, 0.22698378000000002*m_payload*x0*x10 + 0.24862073086542555*x0*x10 + 0.01726794274691388*x0*x5*x8 - 0.6502537427010116*x0*x8 - x12*x18 - x18*x6 - 0.124587*x2*x8, m_payload*x1*x17 + x1*x15 - x1*x16 + x10*x13 + x10*x4 + x10*x7,)


def point1_right(target, m):
    """point1 of the right arm: 2x1 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = x_a**2 + y_a**2
    x1 = m.acos(-0.09471141/m.sqrt(x0)) - m.atan2(x_a, y_a)
    return (m.atan2(m.sin(x1), m.cos(x1)), m.atan2(-m.sqrt(x0 - 0.008970251184188099), -z_a),)


def point2_right(target, m):
    """point2 of the right arm: 2x1 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = x_a**2 + y_a**2
    x1 = m.acos(-0.09471141/m.sqrt(x0)) + m.atan2(x_a, y_a)
    return (m.atan2(-m.sin(x1), m.cos(x1)), m.atan2(m.sqrt(x0 - 0.008970251184188099), -z_a),)


def simplified_ik_right(target, m):
    """simplified_ik of the right arm: 4x4 entries, row-major."""
    x_a = target[0]
    y_a = target[1]
    z_a = target[2]
    x0 = m.atan2(x_a, y_a)
    x1 = x_a**2 + y_a**2
    x2 = m.acos(m.fmax(-1, m.fmin(1, -0.09471141/m.sqrt(x1))))
    x3 = -x0 + x2
    x4 = m.sin(x3)
    x5 = m.cos(x3)
    x6 = m.atan2(x4, x5)
    x7 = m.sqrt(x1 - 0.008970251184188099)
    x8 = -z_a
    x9 = m.atan2(-x7, x8)
    x10 = z_a**2
    x11 = 0.09471141/m.sqrt(x4**2 + x5**2)
    x12 = (-x11*x4 + x_a)**2
    x13 = (x11*x5 + y_a)**2
    x14 = x10 + x12 + x13
    x15 = m.acos(m.fmax(-1, m.fmin(1, 1.5811276602472883*(x14 + 0.027825151639039994)/m.sqrt(x14))))
    x16 = -m.pi
    x17 = 5.88531544473643*x10 - 1.0133199249782947
    x18 = x16 + m.acos(m.fmax(-1, m.fmin(1, -5.88531544473643*x12 - 5.88531544473643*x13 - x17)))
    x19 = x0 + x2
    x20 = m.sin(x19)
    x21 = m.cos(x19)
    x22 = m.atan2(-x20, x21)
    x23 = m.atan2(x7, x8)
    x24 = 0.09471141/m.sqrt(x20**2 + x21**2)
    x25 = (x20*x24 + x_a)**2
    x26 = (x21*x24 + y_a)**2
    x27 = x10 + x25 + x26
    x28 = m.acos(m.fmax(-1, m.fmin(1, 1.5811276602472883*(x27 + 0.027825151639039994)/m.sqrt(x27))))
    x29 = x16 + m.acos(m.fmax(-1, m.fmin(1, -x17 - 5.88531544473643*x25 - 5.88531544473643*x26)))
    return (x6, -x15 + x9, 0, -x18, x6, x15 + x9, 0, x18, x22, x23 - x28, 0, -x29, x22, x23 + x28, 0, x29,)


FUNCTIONS = {
    ('left', 'fk'): fk_left,
    ('left', 'where'): where_left,
    ('left', 'jacobian_base'): jacobian_base_left,
    ('left', 'jacobian_tool'): jacobian_tool_left,
    ('left', 'gravity'): gravity_left,
    ('left', 'point1'): point1_left,
    ('left', 'point2'): point2_left,
    ('left', 'simplified_ik'): simplified_ik_left,
    ('right', 'fk'): fk_right,
    ('right', 'where'): where_right,
    ('right', 'jacobian_base'): jacobian_base_right,
    ('right', 'jacobian_tool'): jacobian_tool_right,
    ('right', 'gravity'): gravity_right,
    ('right', 'point1'): point1_right,
    ('right', 'point2'): point2_right,
    ('right', 'simplified_ik'): simplified_ik_right,
}
