<!--
  Three-dimensional rigid-body monopod for anchoring the 3-D quartic running model (issue 17 §3).

  The planar monopod of monopod.xml freed from the sagittal plane: the robot Raibert's 3-D hopper
  was (a free-floating body, a two-axis gimbal hip, one prismatic leg). Same mass budget, same leg
  (rest length l0 = 1 m, unsprung shank and foot), same actuator limits on the leg and on each hip
  axis; only what the third dimension needs is new.

  Joints: a free joint on the torso (6 DoF: position, and roll, pitch and yaw of the body); the hip
  is a gimbal, "hip_roll" about the torso's x axis then "hip_pitch" about the rolled y axis, so
  that the leg can point anywhere in a cone below the hip; "leg" is the prismatic compression
  s = l0 - l (as in monopod.xml). With both hip angles 0 the leg is along the torso's -z axis.
  The leg direction from the hip towards the foot, in torso axes, is
      (-sin p, cos p sin r, -cos p cos r)      (r = hip_roll, p = hip_pitch),
  i.e. a positive hip_pitch puts the foot behind the hip (as in monopod.xml), a positive hip_roll
  puts it to the torso's left (+y). No yaw joint: the body's yaw is free and not controlled (a
  point foot transmits no yaw moment; Raibert's hopper let its yaw drift as well). The controller
  works in world axes through the measured torso orientation, so the yaw does not matter to it.

  Mass budget (sums to 55.17 kg exactly, the marathon gait's m of Table II):
    torso  51.87 kg   torso, head, arms and the lumped second leg of a ~1.75 m runner
    gimbal  0.20 kg   the hip's roll ring (carries the pitch axis), centred on the hip
    thigh   2.00 kg   hip-mounted leg actuator and upper link (sprung side, turns with the hip)
    shank   0.80 kg   lower leg tube that slides along the leg (unsprung)
    foot    0.30 kg   rubber-soled foot sphere (unsprung)
  torso + gimbal = 52.07 kg, the planar torso. Unsprung part 1.10 kg = 2.0 % of the total.

  Contact: the foot sphere (r = 25 mm) on the floor, friction mu = 0.8 (issue 17's friction cone
  mu_f = 0.8; rubber on concrete is 0.8-1.0, so 0.8 is the cautious end). The template's leg is
  at most ~28-30 deg from the vertical at touchdown, where the force is near 0; at the force peak
  it is close to vertical, so running and turning at 10 m radius ask |F_t|/F_n well below 0.8
  (measured per stride in offline_trial3d.py). condim 3 (sliding friction only): the ball foot
  is a point contact, it transmits no torsion, as the template's point foot does. solref 4 ms,
  critically damped (>= 2 x timestep, MuJoCo's stability rule), solimp as monopod.xml: the foot
  sinks below a millimetre at the peak force (monopod.xml's measurement).
-->
<mujoco model="quartic_monopod3d">
  <compiler angle="radian" autolimits="true"/>

  <!-- 0.5 ms step, control every step (2 kHz); implicitfast as monopod.xml. -->
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0" rgba="0.6 0.6 0.7 1"/>
  </default>

  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.85 0.85 0.85" rgb2="0.7 0.7 0.72"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true"/>
  </asset>

  <worldbody>
    <!-- Flat floor at z = 0; only the foot and the floor collide. -->
    <geom name="floor" type="plane" size="0 0 1" contype="1" conaffinity="1"
          friction="0.8 0.005 0.0001" material="grid"/>
    <light pos="0 0 6" dir="0 0 -1" directional="true"/>

    <!-- Released at the template's apex (offline_trial3d.py sets qpos/qvel). -->
    <body name="torso" pos="0 0 1">
      <freejoint name="root"/>
      <!-- 51.87 kg uniform box 0.30 x 0.30 x 1.00 m: Ixx = Iyy = m(a^2 + c^2)/12
           = 51.87*1.09/12 = 4.71 kg m^2 (roll and pitch: the planar robot's 4.73 less the gimbal),
           Izz = m(a^2 + b^2)/12 = 51.87*0.18/12 = 0.78 kg m^2 (yaw). CoM 18.75 mm above the hip,
           so that the whole robot's CoM is at the hip with the leg vertical at rest length:
           51.87*z = 2.0*0.10 + 0.8*0.60 + 0.3*0.975  ->  z = 0.01875 m. -->
      <inertial pos="0 0 0.01875" mass="51.87" diaginertia="4.71 4.71 0.78"/>
      <geom name="torso_vis" type="box" pos="0 0 0.01875" size="0.15 0.15 0.5"
            rgba="0.3 0.5 0.8 0.6"/>
      <geom name="nose" type="box" pos="0.17 0 0.3" size="0.03 0.03 0.03" rgba="0.9 0.2 0.2 1"/>
      <site name="imu" pos="0 0 0" size="0.02"/>

      <body name="gimbal" pos="0 0 0">
        <!-- Hip roll: hinge about the torso's x axis at the hip. Range +-0.8 rad: turning at
             10 m radius puts the leg ~0.1 rad off the sagittal plane, and with the body's yaw
             free the swing itself can fall on this axis (at 90 deg of yaw between torso and
             travel the swing is all roll, +-0.5 rad); the stop guards wild motion. armature and
             damping as the planar hip (a ~20:1 geared motor, its gearbox friction). -->
        <joint name="hip_roll" type="hinge" axis="1 0 0" range="-0.8 0.8" armature="0.02"
               damping="0.5"/>
        <!-- 0.20 kg ring of ~0.08 m radius: I ~ 0.2*0.08^2/2 = 6.4e-4 kg m^2. -->
        <inertial pos="0 0 0" mass="0.20" diaginertia="0.00064 0.00064 0.00128"/>

        <body name="thigh" pos="0 0 0">
          <!-- Hip pitch: hinge about the rolled y axis, range +-1.5 rad (as monopod.xml). -->
          <joint name="hip_pitch" type="hinge" axis="0 1 0" range="-1.5 1.5" armature="0.02"
                 damping="0.5"/>
          <!-- 2.0 kg at 0.10 m below the hip (as monopod.xml); axisymmetric about the leg. -->
          <inertial pos="0 0 -0.10" mass="2.0" diaginertia="0.007 0.007 0.002"/>
          <geom name="thigh_vis" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.04"
                rgba="0.8 0.4 0.3 1"/>
          <site name="leg_frame" pos="0 0 0" size="0.01"/>

          <body name="shank" pos="0 0 0">
            <!-- Prismatic leg, q = compression s = l0 - l, exactly as monopod.xml (range 0..0.5 m,
                 stop at l0, armature 0.05 kg, damping 1 N s/m, stiff 5 ms end stop). -->
            <joint name="leg" type="slide" axis="0 0 1" range="0 0.50" armature="0.05"
                   damping="1.0" solreflimit="0.005 1"/>
            <!-- Shank + foot, 1.10 kg, CoM 0.7023 m below the hip at q = 0 (monopod.xml). -->
            <inertial pos="0 0 -0.7023" mass="1.10" diaginertia="0.0478 0.0478 0.0005"/>
            <geom name="shank_vis" type="capsule" fromto="0 0 -0.35 0 0 -0.95" size="0.02"
                  rgba="0.9 0.6 0.2 1"/>
            <geom name="foot" type="sphere" pos="0 0 -0.975" size="0.025"
                  contype="1" conaffinity="1" condim="3" friction="0.8 0.005 0.0001"
                  solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.1 0.1 0.1 1"/>
            <site name="foot" pos="0 0 -0.975" size="0.026"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Hip torques, +-300 N m per axis (as monopod.xml's hip): a runner's peak hip torque is
         200-300 N m; the minimum-time swing of the 1.1 kg unsprung leg through ~1 rad in the
         shortest flights (~0.1 s) needs 100-250 N m, the stance posture control of roll and
         pitch well under 300 N m. Both axes alike: with the yaw free, either axis can carry
         the swing. ctrl is the torque on the child (the torso gets the reaction). -->
    <motor name="hip_roll" joint="hip_roll" gear="1" ctrlrange="-300 300" ctrllimited="true"/>
    <motor name="hip_pitch" joint="hip_pitch" gear="1" ctrlrange="-300 300" ctrllimited="true"/>
    <!-- Leg force along the leg, + pushing (gear -1: the coordinate is the compression).
         +-3000 N: the template's peak force is ~1.7 kN at the paper's eps = 5 (Table II) and
         2.1-2.4 kN at the eps = 30 this example runs (NOTES.md); 3 kN leaves margin for the
         touchdown transient and the turn, and is a realistic peak for a hip-mounted linear
         leg drive (5.5 body weights). -->
    <motor name="leg" joint="leg" gear="-1" ctrlrange="-3000 3000" ctrllimited="true"/>
  </actuator>

  <sensor>
    <!-- What a real robot provides: joint encoders, an IMU (orientation, body rates), the foot
         contact force, the leg's direction and rate from the encoders and IMU (kinematics), the
         foot position (kinematics) and a CoM estimate (here exact, MuJoCo's subtree CoM; on
         hardware a state estimator). -->
    <framequat name="torso_quat" objtype="body" objname="torso"/>
    <frameangvel name="torso_angvel" objtype="body" objname="torso"/>
    <framepos name="hip_pos" objtype="site" objname="imu"/>
    <jointpos name="hip_roll_q" joint="hip_roll"/>
    <jointpos name="hip_pitch_q" joint="hip_pitch"/>
    <jointpos name="leg_q" joint="leg"/>
    <jointvel name="hip_roll_qd" joint="hip_roll"/>
    <jointvel name="hip_pitch_qd" joint="hip_pitch"/>
    <jointvel name="leg_qd" joint="leg"/>
    <framezaxis name="leg_zaxis" objtype="site" objname="leg_frame"/>
    <frameangvel name="leg_angvel" objtype="site" objname="leg_frame"/>
    <subtreecom name="com" body="torso"/>
    <subtreelinvel name="com_vel" body="torso"/>
    <touch name="foot_touch" site="foot"/>
    <framepos name="foot_pos" objtype="site" objname="foot"/>
    <framelinvel name="foot_vel" objtype="site" objname="foot"/>
  </sensor>
</mujoco>
