<!--
  Planar rigid-body monopod for anchoring the quartic running model (issue 13).

  Target: the marathon gait of Table II of the quartic paper, total mass m = 55.17 kg and leg rest
  length l0 = 1 m. The body moves in the sagittal (x-z) plane only: slide x, slide z and a pitch
  hinge on the torso (world y axis). Pitch is positive nose-down (rotation about +y turns +x
  towards -z); a positive hip angle puts the foot behind the hip.

  Mass budget (sums to 55.17 kg exactly):
    torso  52.07 kg   torso, head, arms and the lumped second leg of a ~1.75 m runner
    thigh   2.00 kg   hip-mounted leg actuator (motor + transmission) and upper leg link;
                      it rotates with the hip but does not translate along the leg (sprung side)
    shank   0.80 kg   lower leg tube that slides along the leg (unsprung)
    foot    0.30 kg   rubber-soled foot sphere (unsprung)
  Unsprung part (shank + foot) = 1.10 kg = 2.0 % of the total, inside the 1-5 % band of the brief:
  its kinetic energy at touchdown, 1/2 * 1.1 kg * (foot speed)^2, is lost in the impact (about
  17 J at 5.5 m/s without swing-leg retraction), a loss the point-mass template does not have.

  Leg geometry: the hip hinge is at the torso frame origin; the prismatic leg joint "leg" measures
  the compression s = l0 - l directly (q = 0: leg at rest length, foot contact point 1.000 m from
  the hip along the leg; q > 0: shorter). So the template's s and ds/dt are qpos/qvel of "leg".

  Contact: the foot sphere (r = 25 mm) against the floor, friction 1.0 (rubber on concrete is
  0.8-1.0; running needs about |Fx|/Fz <= 0.3 at the marathon gait, so it never slips).
  solref time constant 4 ms (>= 2 x timestep, MuJoCo's stability rule). Measured in the
  120 s command run: the foot sinks 0.7 mm (median over stance) and 0.8 mm at the 2.1 kN peak;
  the 99th percentile, 8 mm, is touchdown impacts (NOTES.md).
-->
<mujoco model="quartic_monopod">
  <compiler angle="radian" autolimits="true"/>

  <!-- 0.5 ms step (issue: timestep <= 1 ms, control at >= 1 kHz; here control runs every step,
       2 kHz). implicitfast: stable with the stiff contact and the position-like swing servos. -->
  <option timestep="0.0005" integrator="implicitfast" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0" rgba="0.6 0.6 0.7 1"/>
  </default>

  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <worldbody>
    <!-- Flat floor at z = 0 (offline_trial.py adds boxes for floor steps). contype/conaffinity 1:
         only the foot and the floor collide (the torso and thigh never touch anything). -->
    <geom name="floor" type="plane" size="0 0 1" contype="1" conaffinity="1"
          friction="1.0 0.005 0.0001" rgba="0.8 0.8 0.8 1"/>
    <light pos="0 -3 4" dir="0 1 -1"/>

    <!-- Released at the template's apex height (offline_trial.py sets qpos/qvel). -->
    <body name="torso" pos="0 0 0">
      <joint name="root_x" type="slide" axis="1 0 0" damping="0"/>
      <joint name="root_z" type="slide" axis="0 0 1" damping="0"/>
      <joint name="root_pitch" type="hinge" axis="0 1 0" damping="0"/>
      <!-- 52.07 kg uniform box 0.30 x 0.30 x 1.00 m: Iyy = m(a^2 + c^2)/12 = 52.07*1.09/12
           = 4.73 kg m^2 (a runner's head-arms-trunk segment is ~3 kg m^2 about its CoM; the lumped
           second leg adds the rest). The CoM sits 18.65 mm above the hip so that the whole
           robot's CoM is at the hip with the leg vertical at rest length:
           52.07*z = 2.0*0.10 + 0.8*0.60 + 0.3*0.975  ->  z = 0.01868 m. -->
      <inertial pos="0 0 0.01868" mass="52.07" diaginertia="4.73 4.73 0.78"/>
      <geom name="torso_vis" type="box" pos="0 0 0.01868" size="0.15 0.15 0.5"
            rgba="0.3 0.5 0.8 0.6"/>
      <site name="imu" pos="0 0 0" size="0.02"/>

      <body name="thigh" pos="0 0 0">
        <!-- Hip: pitch hinge at the CoM. Range +-1.5 rad relative to the torso: the leg works
             within about +-0.6 rad of the torso axis; the stop only guards against wild motion.
             armature 0.02 kg m^2: reflected rotor inertia of a ~20:1 geared hip motor
             (rotor ~5e-5 kg m^2 x 20^2). -->
        <joint name="hip" type="hinge" axis="0 1 0" range="-1.5 1.5" armature="0.02"
               damping="0.5"/>
        <!-- damping: viscous friction of the hip gearbox, 0.5 N m s/rad (~2 N m at the
             peak swing rate), and of the leg transmission, 1 N s/m. -->
        <!-- 2.0 kg at 0.10 m below the hip: leg motor + ball screw housing, Iyy about own CoM
             ~ 2.0 * 0.2^2 / 12 = 0.007 kg m^2. -->
        <inertial pos="0 0 -0.10" mass="2.0" diaginertia="0.007 0.007 0.002"/>
        <geom name="thigh_vis" type="capsule" fromto="0 0 0 0 0 -0.25" size="0.04"
              rgba="0.8 0.4 0.3 1"/>

        <body name="shank" pos="0 0 0">
          <!-- Prismatic leg, q = compression s = l0 - l (axis +z of the thigh: q > 0 moves the
               shank up towards the hip). Range 0..0.50 m: q = 0 is the mechanical stop at the
               rest length l0 (the leg cannot get longer than the template's leg); 0.50 m is the
               bottom-out stop (template compressions are below 0.2 m; flight retraction
               <= 0.25 m). armature 0.05 kg: reflected inertia of the leg transmission (a low-
               ratio belt or cable drive, not a high-lead ball screw, so the unsprung inertia
               stays close to the shank+foot mass). solreflimit 5 ms, critically damped: a stiff
               rubber end stop (MuJoCo's default 20 ms lets the leg overshoot ℓ0 by centimetres). -->
          <joint name="leg" type="slide" axis="0 0 1" range="0 0.50" armature="0.05"
                 damping="1.0" solreflimit="0.005 1"/>
          <!-- Shank + foot as one rigid unsprung body, 1.10 kg:
                 shank tube 0.80 kg, CoM 0.600 m below the hip at q = 0, length 0.5 m
                   (own Iyy = 0.8 * 0.5^2 / 12 = 0.0167 kg m^2);
                 foot 0.30 kg sphere r = 25 mm, centre 0.975 m below the hip at q = 0, so its
                   lowest point (the contact point with the leg vertical) is l0 = 1.000 m away.
               Combined CoM (0.8*0.600 + 0.3*0.975)/1.1 = 0.7023 m below the hip; Iyy about it
               0.0167 + 0.8*0.1023^2 + 0.3*0.2727^2 + 0.4*0.3*0.025^2 = 0.0478 kg m^2.
               (Explicit inertial: the geoms below carry no mass.) -->
          <inertial pos="0 0 -0.7023" mass="1.10" diaginertia="0.0478 0.0478 0.0005"/>
          <geom name="shank_vis" type="capsule" fromto="0 0 -0.35 0 0 -0.95" size="0.02"
                rgba="0.9 0.6 0.2 1"/>
          <!-- Foot contact: solref 4 ms / critically damped, friction 1.0. -->
          <geom name="foot" type="sphere" pos="0 0 -0.975" size="0.025"
                contype="1" conaffinity="1" condim="3" friction="1.0 0.005 0.0001"
                solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.1 0.1 0.1 1"/>
          <site name="foot" pos="0 0 -0.975" size="0.026"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Hip torque: +-300 N m. A runner's peak hip torque is ~200-300 N m; the swing of a 1.1 kg
         unsprung leg through ~1 rad in a 90 ms flight (the slowest gait) needs ~100-250 N m, the
         posture control in stance well under 300 N m. ctrl is the torque on the thigh (the torso
         gets the reaction). -->
    <motor name="hip" joint="hip" gear="1" ctrlrange="-300 300" ctrllimited="true"/>
    <!-- Leg force along the leg, positive = pushing (extending): gear -1 because the joint
         coordinate is the compression. +-3000 N: the template's peak force is 1.7 kN at eps = 5
         and 2.1-2.4 kN at eps = 30 (5.46-5.8 m/s), i.e. 3-4.5 body weights; 3 kN leaves margin
         for the touchdown transient and is a realistic peak for a hip-mounted linear leg drive.
         Negative force retracts the leg in flight. -->
    <motor name="leg" joint="leg" gear="-1" ctrlrange="-3000 3000" ctrllimited="true"/>
  </actuator>

  <sensor>
    <!-- What a real robot provides: joint encoders, an IMU (pitch, rate), foot contact force,
         and a CoM estimate (here exact from MuJoCo's subtree CoM; on hardware a state
         estimator). -->
    <jointpos name="x" joint="root_x"/>
    <jointpos name="z" joint="root_z"/>
    <jointpos name="pitch" joint="root_pitch"/>
    <jointpos name="hip_q" joint="hip"/>
    <jointpos name="leg_q" joint="leg"/>
    <jointvel name="pitch_rate" joint="root_pitch"/>
    <jointvel name="hip_qd" joint="hip"/>
    <jointvel name="leg_qd" joint="leg"/>
    <subtreecom name="com" body="torso"/>
    <subtreelinvel name="com_vel" body="torso"/>
    <touch name="foot_touch" site="foot"/>
    <framepos name="foot_pos" objtype="site" objname="foot"/>
    <!-- Foot velocity: only for the energy bookkeeping of offline_trial.py (impact loss). -->
    <framelinvel name="foot_vel" objtype="site" objname="foot"/>
  </sensor>
</mujoco>
