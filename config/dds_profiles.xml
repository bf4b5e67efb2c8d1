<?xml version="1.0" encoding="UTF-8"?>
<!-- tauguard's Fast DDS 2.9 profiles (DESIGN.md §2). QoS lives here, not in code: every
     participant and endpoint is created from a profile by name.
     Participant profiles (choose with ‑‑participant-profile or TAUGUARD_PARTICIPANT_PROFILE):
       tauguard_local   : UDP on loopback only + shared memory (one host; the default, and
                          what the tests use: nothing leaves 127.0.0.1)
       tauguard_loopback_udp : UDP on loopback only, no shared memory (what separate hosts see)
       tauguard_network : UDP on every interface, no shared memory (containers, several hosts)
     Endpoint profiles are named after the topic. Deadlines are 3 control periods (3 ms):
     one period is missed by scheduling jitter alone on a loaded machine, and the bridge's
     watchdog, not the deadline, decides on safe torque. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tauguard_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tauguard_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tauguard_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tauguard_udp_deep</transport_id>
        <type>UDPv4</type>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="tauguard_local" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>tauguard_udp_loopback</transport_id>
          <transport_id>tauguard_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="tauguard_loopback_udp">
      <rtps>
        <userTransports>
          <transport_id>tauguard_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="tauguard_network">
      <rtps>
        <userTransports>
          <transport_id>tauguard_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- As tauguard_network, with 4 MB socket receive buffers (the kernel caps them at
         net.core.rmem_max): for a recorder that may be descheduled for a while on a loaded
         machine (the network-namespace tests' recorder), so that it loses nothing the network
         delivered. The control processes keep tauguard_network. -->
    <participant profile_name="tauguard_network_recorder">
      <rtps>
        <userTransports>
          <transport_id>tauguard_udp_deep</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- High-rate control streams: best effort, keep last 1, deadline 3 ms. -->
    <data_writer profile_name="joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_writer profile_name="torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_reader>
    <data_writer profile_name="contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_writer>
    <data_reader profile_name="contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline>
      </qos>
    </data_reader>

    <!-- Targets and configuration: reliable. -->
    <data_writer profile_name="task_target">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="task_target">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <data_writer profile_name="robot_description">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_description">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Monitoring: best effort, a little history so a slow monitor drops nothing at 1 Hz. -->
    <data_writer profile_name="controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_reader>
    <data_writer profile_name="latency_report">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="latency_report">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>
    <!-- The monitor counts every sample of the control streams: same QoS, deeper history
         (a keep-last-1 reader polled by a slower loop would report its own overwrites as loss),
         and no data sharing: a data-sharing reader reads the writer's own keep-last-1 pool and
         sees a sample only if it looks before the next one overwrites it. -->
    <data_reader profile_name="monitor.joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="monitor.torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="monitor.contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="monitor.controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>200</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <!-- Recorders (demo, experiments, tests): as the monitor's, with 2 s of history, so a
         recorder descheduled on a loaded machine loses nothing. -->
    <data_reader profile_name="recorder.joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="recorder.torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="recorder.contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
    <data_reader profile_name="recorder.controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
