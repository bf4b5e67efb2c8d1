<?xml version="1.0" encoding="UTF-8"?>
<!-- tauguard's DDS Security governance (OMG DDS Security 1.1, Fast DDS 2.9 builtin
     Access-Permissions plugin). scripts/make_security.sh signs it with the permissions CA
     (S/MIME) into governance.p7s; docs/security.md explains each choice.
     Fast DDS reads the elements in exactly this order. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>0</min><max>232</max></id_range>
      </domains>
      <!-- Only participants with an identity from the identity CA take part ... -->
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <!-- ... and only with a permissions document signed by the permissions CA. -->
      <enable_join_access_control>true</enable_join_access_control>
      <!-- Endpoint discovery and liveliness on the secure builtin endpoints, encrypted. -->
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <!-- No whole-message protection: every user topic below has its own submessage
           protection, so RTPS-level protection would encrypt every sample a second time on
           the 1 kHz path. -->
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <!-- The control path and what commands the robot: authenticated, access controlled,
             every DATA submessage (its writer id, sequence number and payload) signed with
             AES-GMAC (metadata SIGN); not encrypted (payload NONE): the cheapest protection
             that still authenticates every sample (docs/security.md, "The cost").
             bench_ping / bench_pong: the latency benchmark's raw ping-pong, protected like
             the control streams it stands for. -->
        <topic_rule>
          <topic_expression>joint_state</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>torque_command</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>contact_pairs</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <!-- obstacles (issue 14): only identities permitted to publish it can be a source. -->
          <topic_expression>obstacles</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>task_target</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>bench_*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
        <!-- Everything else (robot_description, controller_status, latency_report): access
             controlled and signed (GMAC), so no one without the right can publish them or
             forge a sample; not secret, so not encrypted. A topic no rule matches could not
             be created at all: this rule is the catch-all and must stay last. -->
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
