<?xml version="1.0" encoding="UTF-8"?>
<!-- monitor: reads everything, publishes nothing (also the identity of recorders: demo, tests, bench).
     Template: scripts/make_security.sh fills in the subject and validity and signs it
     with the permissions CA. Default DENY: whatever is not listed is refused. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="monitor">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <subscribe>
          <topics>
            <topic>joint_state</topic>
            <topic>torque_command</topic>
            <topic>contact_pairs</topic>
            <topic>task_target</topic>
            <topic>robot_description</topic>
            <topic>collision_description</topic>
            <topic>controller_description</topic>
            <topic>controller_status</topic>
            <topic>latency_report</topic>
            <topic>obstacles</topic>
          </topics>
        </subscribe>
        <!-- The 1 kHz streams from the observers' copies (services/dds/observer_copy.hpp),
             in the observers' partition. -->
        <subscribe>
          <topics>
            <topic>joint_state</topic>
            <topic>torque_command</topic>
            <topic>contact_pairs</topic>
            <topic>controller_status</topic>
          </topics>
          <partitions><partition>tauguard_observers</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
