<?xml version="1.0" ?>
<!--
  lindelta-ref: the reference linear delta robot (docs/model.md §2.3), SI units.

  How lindelta reads this file (src/config/urdf_loader.cpp). Names are the contract:

    rail_i (i = 1, 2, 3)   prismatic joint, parent = the root link (the static
                           platform). Its origin composed with the origin of the first
                           U joint below it is f0_i, the slider's U-joint centre at d = 0;
                           its axis, rotated by the origin, is the rail direction s_i
                           (normalised; +d moves the slider along it); its <limit>
                           lower/upper is the rail travel [d_min, d_max].
    rail_i's child         the slider (carriage + U joint): <inertial> mass = m_s.
    link_i                 the parallelogram (both rods): <inertial> mass = m_l, its
                           centre of mass at mid-length. It hangs from the slider by a
                           universal joint written as two revolute joints whose axes
                           intersect (the second has a zero origin); the cross between
                           them carries no mass. The frame of link_i sits at the U-joint
                           centre F_i.

  URDF describes trees, so each of the three closed loops is cut at the platform
  joint, and the two halves of the cut are named:

    link_i_tip             a massless frame, fixed to link_i: the link's lower joint
                           centre. Its distance from link_i's frame is the link
                           length l_i.
    platform_joint_i       a massless frame, fixed to `platform`: the platform joint
                           centre B_i; its offset from the platform frame is b_i.

  Loop closure i:  origin of link_i_tip == origin of platform_joint_i, i.e.
  |P + b_i - F_i| = l_i. A solver (or a simulator that supports loops) joins these
  two frames with a spherical constraint; lindelta solves the loops in closed form.

    platform               the moving platform, joined to the root by a floating joint
                           (it only translates; its frame origin is the platform centre
                           P, orientation = base): <inertial> mass = m_p.

  The link inertias below are those of two slender rods 60 mm apart; the model uses
  (m_l l^2 / 12)(E - e e^T) for a parallelogram, which is exact for slender rods.
  Every <inertial> must be a real body (mass > 0, inertia positive definite);
  mass anywhere the model cannot carry it is an error, not silently dropped.
  Drive data (pulley radius, rotor inertia, friction, encoder) live in lindelta.yaml.
-->
<robot name="lindelta-ref">
    <link name="base" />
    <!-- ===================== chain 1 (phi = 0 deg) ===================== -->
    <joint name="rail_1" type="prismatic">
        <parent link="base" />
        <child link="slider_1" />
        <origin xyz="0.597801529892098 -0.000521120856530713 0.0397730298487566" rpy="0 0 0" />
        <axis xyz="-0.616996423198773 -0.00649412531730564 -0.786939159081745" />
        <!-- effort: 1.91 N·m peak motor torque / 0.031 m pulley radius -->
        <limit lower="0.30053212585879" upper="0.90053212585879" effort="61.6" velocity="1.0" />
    </joint>
    <link name="slider_1">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0" />
            <mass value="0.8" />
            <inertia ixx="0.000347" ixy="0" ixz="0" iyy="0.000533" iyz="0" izz="0.000667" />
        </inertial>
    </link>
    <joint name="slider_1_u" type="revolute">
        <parent link="slider_1" />
        <child link="slider_1_cross" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="0 1 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="slider_1_cross" />
    <joint name="link_1_u" type="revolute">
        <parent link="slider_1_cross" />
        <child link="link_1" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="1 0 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="link_1">
        <inertial>
            <origin xyz="0 0 -0.300213219197173" rpy="0 0 0" />
            <mass value="0.12" />
            <inertia ixx="0.003708" ixy="0" ixz="0" iyy="0.0036" iyz="0" izz="0.000108" />
        </inertial>
    </link>
    <joint name="link_1_tip_joint" type="fixed">
        <parent link="link_1" />
        <child link="link_1_tip" />
        <origin xyz="0 0 -0.600426438394347" rpy="0 0 0" />
    </joint>
    <link name="link_1_tip" />
    <!-- ===================== chain 2 (phi = 120 deg) ===================== -->
    <joint name="rail_2" type="prismatic">
        <parent link="base" />
        <child link="slider_2" />
        <origin xyz="-0.300096601143637 0.518961141770413 0.0398233506383898" rpy="0 0 0" />
        <axis xyz="0.298493341034209 -0.532580416604107 -0.791997364394624" />
        <limit lower="0.299964248152584" upper="0.899964248152584" effort="61.6" velocity="1.0" />
    </joint>
    <link name="slider_2">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 2.0943951023931953" />
            <mass value="0.8" />
            <inertia ixx="0.000347" ixy="0" ixz="0" iyy="0.000533" iyz="0" izz="0.000667" />
        </inertial>
    </link>
    <joint name="slider_2_u" type="revolute">
        <parent link="slider_2" />
        <child link="slider_2_cross" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="-0.866025403784439 -0.5 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="slider_2_cross" />
    <joint name="link_2_u" type="revolute">
        <parent link="slider_2_cross" />
        <child link="link_2" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="-0.5 0.866025403784439 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="link_2">
        <inertial>
            <origin xyz="0 0 -0.299883613568873" rpy="0 0 2.0943951023931953" />
            <mass value="0.12" />
            <inertia ixx="0.003708" ixy="0" ixz="0" iyy="0.0036" iyz="0" izz="0.000108" />
        </inertial>
    </link>
    <joint name="link_2_tip_joint" type="fixed">
        <parent link="link_2" />
        <child link="link_2_tip" />
        <origin xyz="0 0 -0.599767227137745" rpy="0 0 0" />
    </joint>
    <link name="link_2_tip" />
    <!-- ===================== chain 3 (phi = 240 deg) ===================== -->
    <joint name="rail_3" type="prismatic">
        <parent link="base" />
        <child link="slider_3" />
        <origin xyz="-0.299805365575399 -0.518205045716765 0.0396192319401909" rpy="0 0 0" />
        <axis xyz="0.305112078072004 0.534528392230263 -0.788153549579213" />
        <limit lower="0.300890407830194" upper="0.900890407830194" effort="61.6" velocity="1.0" />
    </joint>
    <link name="slider_3">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 4.1887902047863905" />
            <mass value="0.8" />
            <inertia ixx="0.000347" ixy="0" ixz="0" iyy="0.000533" iyz="0" izz="0.000667" />
        </inertial>
    </link>
    <joint name="slider_3_u" type="revolute">
        <parent link="slider_3" />
        <child link="slider_3_cross" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="0.866025403784438 -0.5 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="slider_3_cross" />
    <joint name="link_3_u" type="revolute">
        <parent link="slider_3_cross" />
        <child link="link_3" />
        <origin xyz="0 0 0" rpy="0 0 0" />
        <axis xyz="-0.5 -0.866025403784438 0" />
        <limit lower="-1.5" upper="1.5" effort="0" velocity="20" />
    </joint>
    <link name="link_3">
        <inertial>
            <origin xyz="0 0 -0.299810853802714" rpy="0 0 4.1887902047863905" />
            <mass value="0.12" />
            <inertia ixx="0.003708" ixy="0" ixz="0" iyy="0.0036" iyz="0" izz="0.000108" />
        </inertial>
    </link>
    <joint name="link_3_tip_joint" type="fixed">
        <parent link="link_3" />
        <child link="link_3_tip" />
        <origin xyz="0 0 -0.599621707605427" rpy="0 0 0" />
    </joint>
    <link name="link_3_tip" />
    <!-- ===================== moving platform ===================== -->
    <joint name="platform_float" type="floating">
        <parent link="base" />
        <child link="platform" />
        <origin xyz="0 0 -0.9" rpy="0 0 0" />
    </joint>
    <link name="platform">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0" />
            <mass value="0.35" />
            <inertia ixx="0.00056" ixy="0" ixz="0" iyy="0.00056" iyz="0" izz="0.00112" />
        </inertial>
    </link>
    <joint name="platform_joint_1_fixed" type="fixed">
        <parent link="platform" />
        <child link="platform_joint_1" />
        <origin xyz="0.0636329225690713 -0.000155298382401127 0.000224066665867064" rpy="0 0 0" />
    </joint>
    <link name="platform_joint_1" />
    <joint name="platform_joint_2_fixed" type="fixed">
        <parent link="platform" />
        <child link="platform_joint_2" />
        <origin xyz="-0.0308634680441057 0.0536021630859652 -0.000294376011273781" rpy="0 0 0" />
    </joint>
    <link name="platform_joint_2" />
    <joint name="platform_joint_3_fixed" type="fixed">
        <parent link="platform" />
        <child link="platform_joint_3" />
        <origin xyz="-0.0321345944025916 -0.0546791436261725 6.19794555123756e-05" rpy="0 0 0" />
    </joint>
    <link name="platform_joint_3" />
</robot>
