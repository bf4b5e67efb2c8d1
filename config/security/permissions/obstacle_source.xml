<?xml version="1.0" encoding="UTF-8"?>
<!-- obstacle_source (tauguard obstacles, issue 14): publishes obstacle sets; reads the
     simulated robot's joint_state for its --sim-clock (the obstacles move in simulation time).
     Template: scripts/make_security.sh fills in the subject and validity and signs it
     with the permissions CA. Default DENY: whatever is not listed is refused. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="obstacle_source">
      <subject_name>@SUBJECT@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
            <topic>obstacles</topic>
            <topic>latency_report</topic>
          </topics>
        </publish>
        <!-- The deferred partition (docs/dds.md "The collision server's states"): joint_state
             written once the loop's round trip is done, for the readers off its critical path. -->
        <subscribe>
          <topics>
            <topic>joint_state</topic>
          </topics>
          <partitions><partition>tauguard_deferred</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
