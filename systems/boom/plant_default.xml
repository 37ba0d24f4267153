<!-- numerics=48737fc32badf9e4 (numpy 2.4.6 (OpenBLAS 0.3.31.188.0 SkylakeX), scipy 1.17.1 (OpenBLAS 0.3.30 SkylakeX), x86_64, Python 3.11.7): the numeric environment this MJCF was generated in (python -m systems.boom.export; docs/numerics.md) -->
<mujoco model="flexible_hydraulic_boom">
  <compiler angle="radian"/>

  <option timestep="0.0005" integrator="implicitfast" jacobian="dense">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <worldbody>
    <geom name="floor" size="4 2 0.05" type="plane" contype="0" conaffinity="0" rgba="0.85 0.85 0.85 1"/>
    <body name="base" pos="0 0 1.6">
      <inertial pos="-0.163886 0 0.0523584" mass="58.22" diaginertia="5.88 5.88 5.88"/>
      <geom name="base_column" size="0.06 0.825" pos="-0.15 0 -0.775" quat="0 1 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1" mass="0"/>
      <geom name="base_lug" size="0.03 0.340689" pos="0.0199207 0 -0.295289" quat="0.966111 0 -0.258126 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1" mass="0"/>
      <site name="pivot"/>
      <site name="base_pin" pos="0.189841 0 -0.590579"/>
      <body name="boom_link" quat="0.980478 0 -0.196631 0">
        <inertial pos="0.14927 0 -0.0867097" mass="5.01" diaginertia="0.21 0.21 0.21"/>
        <joint name="boom_pivot" ref="0.395841" axis="0 -1 0"/>
        <geom name="boom_root_geom" size="0.237047 0.03 0.03" pos="0.237047 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.45 0.5 0.58 1" mass="0"/>
        <geom name="boom_bracket_front" size="0.02 0.200036" pos="0.474093 0 -0.200036" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.4 0.4 0.45 1" mass="0"/>
        <geom name="boom_bracket_rear" size="0.02 0.31017" pos="0.237047 0 -0.200036" quat="0.906897 0 -0.421352 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.4 0.4 0.45 1" mass="0"/>
        <site name="boom_rod_pin" pos="0.474093 0 -0.400073"/>
        <site name="clamp" pos="0.474093 0 0"/>
        <body name="boom_seg_0" pos="0.474093 0 0">
          <inertial pos="0.111831 0 0" mass="1.20093" diaginertia="0.00130421 0.00565842 0.00565842"/>
          <geom name="boom_seg_0_geom" size="0.111831 0.03 0.03" pos="0.111831 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
          <site name="boom_seg_0_mid" pos="0.111831 0 0"/>
          <body name="boom_seg_1" pos="0.223661 0 0">
            <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
            <joint name="boom_hinge_1" stiffness="166897" damping="27.3222" axis="0 -1 0"/>
            <geom name="boom_seg_1_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
            <site name="boom_seg_1_mid" pos="0.223661 0 0"/>
            <body name="boom_seg_2" pos="0.447323 0 0">
              <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
              <joint name="boom_hinge_2" stiffness="174993" damping="28.6476" axis="0 -1 0"/>
              <geom name="boom_seg_2_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
              <site name="boom_seg_2_mid" pos="0.223661 0 0"/>
              <body name="boom_seg_3" pos="0.447323 0 0">
                <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                <joint name="boom_hinge_3" stiffness="179200" damping="29.3362" axis="0 -1 0"/>
                <geom name="boom_seg_3_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                <site name="boom_seg_3_mid" pos="0.223661 0 0"/>
                <site name="imu_1" pos="0.223661 0 0.03"/>
                <body name="boom_seg_4" pos="0.447323 0 0">
                  <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                  <joint name="boom_hinge_4" stiffness="180048" damping="29.4751" axis="0 -1 0"/>
                  <geom name="boom_seg_4_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                  <site name="boom_seg_4_mid" pos="0.223661 0 0"/>
                  <body name="boom_seg_5" pos="0.447323 0 0">
                    <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                    <joint name="boom_hinge_5" stiffness="178306" damping="29.1899" axis="0 -1 0"/>
                    <geom name="boom_seg_5_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                    <site name="boom_seg_5_mid" pos="0.223661 0 0"/>
                    <body name="boom_seg_6" pos="0.447323 0 0">
                      <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                      <joint name="boom_hinge_6" stiffness="174848" damping="28.6239" axis="0 -1 0"/>
                      <geom name="boom_seg_6_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                      <site name="boom_seg_6_mid" pos="0.223661 0 0"/>
                      <site name="imu_2" pos="0.223661 0 0.03"/>
                      <body name="boom_seg_7" pos="0.447323 0 0">
                        <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                        <joint name="boom_hinge_7" stiffness="170556" damping="27.9211" axis="0 -1 0"/>
                        <geom name="boom_seg_7_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                        <site name="boom_seg_7_mid" pos="0.223661 0 0"/>
                        <body name="boom_seg_8" pos="0.447323 0 0">
                          <inertial pos="0.223661 0 0" mass="2.40186" diaginertia="0.00260842 0.0413547 0.0413547"/>
                          <joint name="boom_hinge_8" stiffness="166254" damping="27.217" axis="0 -1 0"/>
                          <geom name="boom_seg_8_geom" size="0.223661 0.03 0.03" pos="0.223661 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                          <site name="boom_seg_8_mid" pos="0.223661 0 0"/>
                          <body name="boom_seg_9" pos="0.447323 0 0">
                            <inertial pos="0.111831 0 0" mass="1.20093" diaginertia="0.00130421 0.00565842 0.00565842"/>
                            <joint name="boom_hinge_9" stiffness="162694" damping="26.6341" axis="0 -1 0"/>
                            <geom name="boom_seg_9_geom" size="0.111831 0.03 0.03" pos="0.111831 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.55 0.6 0.68 1" mass="0"/>
                            <site name="boom_seg_9_mid" pos="0.111831 0 0"/>
                            <site name="imu_3" pos="0.223661 0 0.03"/>
                            <body name="tip_load" pos="0.223661 0 0">
                              <inertial pos="0 0 0" mass="60" diaginertia="0.38802 0.38802 0.38802"/>
                              <geom name="tip_load_geom" size="0.0984911 0.0984911 0.0984911" type="box" contype="0" conaffinity="0" group="1" rgba="0.85 0.45 0.1 1" mass="0"/>
                              <site name="tip"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="cylinder" pos="0.189841 0 -0.590579" quat="0.923311 0 -0.384054 0">
        <inertial pos="0.2 0 0" mass="2.32" diaginertia="0.22 0.22 0.22"/>
        <joint name="cylinder_pivot" ref="0.788365" axis="0 -1 0"/>
        <geom name="cylinder_barrel" size="0.0235 0.21" pos="0.21 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.35 0.7 1" mass="0"/>
        <body name="piston">
          <inertial pos="0.32 0 0" mass="2.3" diaginertia="0.21 0.21 0.21"/>
          <joint name="piston_stroke" type="slide" solreflimit="0.001" solimplimit="0.99 0.999" range="0 0.3" axis="1 0 0" limited="true"/>
          <geom name="piston_rod" size="0.0125 0.2" pos="0.37 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.82 1" mass="0"/>
          <site name="rod_eye" pos="0.57 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="boom_damping_1" damping="0.00265951" springlength="0">
      <joint joint="boom_hinge_1" coef="0.0541679"/>
      <joint joint="boom_hinge_2" coef="-0.170313"/>
      <joint joint="boom_hinge_3" coef="0.194597"/>
      <joint joint="boom_hinge_4" coef="-0.0293621"/>
      <joint joint="boom_hinge_5" coef="-0.257115"/>
      <joint joint="boom_hinge_6" coef="0.520322"/>
      <joint joint="boom_hinge_7" coef="-0.609051"/>
      <joint joint="boom_hinge_8" coef="0.438897"/>
      <joint joint="boom_hinge_9" coef="-0.170036"/>
    </fixed>
    <fixed name="boom_damping_2" damping="0.0027632" springlength="0">
      <joint joint="boom_hinge_1" coef="-0.10309"/>
      <joint joint="boom_hinge_2" coef="0.362013"/>
      <joint joint="boom_hinge_3" coef="-0.568541"/>
      <joint joint="boom_hinge_4" coef="0.570307"/>
      <joint joint="boom_hinge_5" coef="-0.411938"/>
      <joint joint="boom_hinge_6" coef="0.19262"/>
      <joint joint="boom_hinge_7" coef="-0.0199581"/>
      <joint joint="boom_hinge_8" coef="-0.0431541"/>
      <joint joint="boom_hinge_9" coef="0.0278374"/>
    </fixed>
    <fixed name="boom_damping_3" damping="0.0043384" springlength="0">
      <joint joint="boom_hinge_1" coef="0.161309"/>
      <joint joint="boom_hinge_2" coef="-0.439165"/>
      <joint joint="boom_hinge_3" coef="0.335946"/>
      <joint joint="boom_hinge_4" coef="0.168973"/>
      <joint joint="boom_hinge_5" coef="-0.484147"/>
      <joint joint="boom_hinge_6" coef="0.255515"/>
      <joint joint="boom_hinge_7" coef="0.259346"/>
      <joint joint="boom_hinge_8" coef="-0.455964"/>
      <joint joint="boom_hinge_9" coef="0.254661"/>
    </fixed>
    <fixed name="boom_damping_4" damping="0.00899556" springlength="0">
      <joint joint="boom_hinge_1" coef="-0.21961"/>
      <joint joint="boom_hinge_2" coef="0.437708"/>
      <joint joint="boom_hinge_3" coef="-0.00449338"/>
      <joint joint="boom_hinge_4" coef="-0.465317"/>
      <joint joint="boom_hinge_5" coef="0.0867956"/>
      <joint joint="boom_hinge_6" coef="0.448709"/>
      <joint joint="boom_hinge_7" coef="-0.164194"/>
      <joint joint="boom_hinge_8" coef="-0.387199"/>
      <joint joint="boom_hinge_9" coef="0.397351"/>
    </fixed>
    <fixed name="boom_damping_5" damping="0.0208746" springlength="0">
      <joint joint="boom_hinge_1" coef="0.267375"/>
      <joint joint="boom_hinge_2" coef="-0.343523"/>
      <joint joint="boom_hinge_3" coef="-0.277452"/>
      <joint joint="boom_hinge_4" coef="0.256545"/>
      <joint joint="boom_hinge_5" coef="0.404183"/>
      <joint joint="boom_hinge_6" coef="-0.0676658"/>
      <joint joint="boom_hinge_7" coef="-0.42221"/>
      <joint joint="boom_hinge_8" coef="-0.0774057"/>
      <joint joint="boom_hinge_9" coef="0.561705"/>
    </fixed>
    <fixed name="boom_damping_6" damping="0.0531431" springlength="0">
      <joint joint="boom_hinge_1" coef="-0.316138"/>
      <joint joint="boom_hinge_2" coef="0.214266"/>
      <joint joint="boom_hinge_3" coef="0.390557"/>
      <joint joint="boom_hinge_4" coef="0.120658"/>
      <joint joint="boom_hinge_5" coef="-0.287226"/>
      <joint joint="boom_hinge_6" coef="-0.401608"/>
      <joint joint="boom_hinge_7" coef="-0.092126"/>
      <joint joint="boom_hinge_8" coef="0.352875"/>
      <joint joint="boom_hinge_9" coef="0.557008"/>
    </fixed>
    <fixed name="boom_damping_7" damping="0.193649" springlength="0">
      <joint joint="boom_hinge_1" coef="0.409983"/>
      <joint joint="boom_hinge_2" coef="-0.0387996"/>
      <joint joint="boom_hinge_3" coef="-0.347991"/>
      <joint joint="boom_hinge_4" coef="-0.406724"/>
      <joint joint="boom_hinge_5" coef="-0.210332"/>
      <joint joint="boom_hinge_6" coef="0.119692"/>
      <joint joint="boom_hinge_7" coef="0.396651"/>
      <joint joint="boom_hinge_8" coef="0.472255"/>
      <joint joint="boom_hinge_9" coef="0.323981"/>
    </fixed>
    <fixed name="boom_damping_8" damping="1.81838" springlength="0">
      <joint joint="boom_hinge_1" coef="-0.517605"/>
      <joint joint="boom_hinge_2" coef="-0.234384"/>
      <joint joint="boom_hinge_3" coef="0.0283569"/>
      <joint joint="boom_hinge_4" coef="0.244505"/>
      <joint joint="boom_hinge_5" coef="0.388714"/>
      <joint joint="boom_hinge_6" coef="0.444205"/>
      <joint joint="boom_hinge_7" coef="0.407983"/>
      <joint joint="boom_hinge_8" coef="0.292862"/>
      <joint joint="boom_hinge_9" coef="0.126204"/>
    </fixed>
    <fixed name="boom_damping_9" damping="440.1" springlength="0">
      <joint joint="boom_hinge_1" coef="0.552047"/>
      <joint joint="boom_hinge_2" coef="0.4849"/>
      <joint joint="boom_hinge_3" coef="0.417848"/>
      <joint joint="boom_hinge_4" coef="0.35105"/>
      <joint joint="boom_hinge_5" coef="0.284723"/>
      <joint joint="boom_hinge_6" coef="0.219141"/>
      <joint joint="boom_hinge_7" coef="0.154621"/>
      <joint joint="boom_hinge_8" coef="0.0915127"/>
      <joint joint="boom_hinge_9" coef="0.0301893"/>
    </fixed>
    <fixed name="boom_armature_1" armature="0.105834" springlength="0">
      <joint joint="boom_hinge_1" coef="0.0131113"/>
      <joint joint="boom_hinge_2" coef="-0.0459437"/>
      <joint joint="boom_hinge_3" coef="0.0648738"/>
      <joint joint="boom_hinge_4" coef="-0.0446855"/>
      <joint joint="boom_hinge_5" coef="-0.00158607"/>
      <joint joint="boom_hinge_6" coef="0.0462705"/>
      <joint joint="boom_hinge_7" coef="-0.0647163"/>
      <joint joint="boom_hinge_8" coef="0.0480441"/>
      <joint joint="boom_hinge_9" coef="-0.018529"/>
    </fixed>
    <fixed name="boom_armature_2" armature="0.650321" springlength="0">
      <joint joint="boom_hinge_1" coef="-0.00548085"/>
      <joint joint="boom_hinge_2" coef="0.021717"/>
      <joint joint="boom_hinge_3" coef="-0.0402637"/>
      <joint joint="boom_hinge_4" coef="0.0518344"/>
      <joint joint="boom_hinge_5" coef="-0.054519"/>
      <joint joint="boom_hinge_6" coef="0.0485437"/>
      <joint joint="boom_hinge_7" coef="-0.0361804"/>
      <joint joint="boom_hinge_8" coef="0.0199763"/>
      <joint joint="boom_hinge_9" coef="-0.00650451"/>
    </fixed>
  </tendon>

  <equality>
    <connect name="rod_pin" site1="rod_eye" site2="boom_rod_pin" solref="0.001" solimp="0.99 0.999"/>
  </equality>

  <actuator>
    <general name="cylinder_force" joint="piston_stroke" ctrllimited="false"/>
  </actuator>

  <sensor>
    <jointpos joint="boom_pivot" name="boom_angle"/>
    <gyro site="imu_1" name="imu_1_gyro"/>
    <accelerometer site="imu_1" name="imu_1_accel"/>
    <gyro site="imu_2" name="imu_2_gyro"/>
    <accelerometer site="imu_2" name="imu_2_accel"/>
    <gyro site="imu_3" name="imu_3_gyro"/>
    <accelerometer site="imu_3" name="imu_3_accel"/>
    <jointvel joint="boom_pivot" name="boom_rate"/>
    <jointpos joint="piston_stroke" name="piston_pos"/>
    <jointvel joint="piston_stroke" name="piston_vel"/>
    <framepos objtype="site" objname="tip" name="tip_pos"/>
    <framelinvel objtype="site" objname="tip" name="tip_linvel"/>
    <jointlimitfrc joint="piston_stroke" name="piston_endstop_force"/>
  </sensor>

  <keyframe>
    <key name="rest" qpos="0.395841 -0.0147318 -0.0122063 -0.0101653 -0.00841926 -0.00683695 -0.00532724 -0.0038301 -0.00231342 -0.000772841 0.788365 0"/>
  </keyframe>
</mujoco>
