<?xml version="1.0" encoding="UTF-8"?>
<!-- tauguard's Fast DDS 2.9 profiles (DESIGN.md §2). QoS lives here, not in code: every
     participant and endpoint is created from a profile by name.
     Participant profiles (choose with ‑‑participant-profile or TAUGUARD_PARTICIPANT_PROFILE):
       tauguard_local   : UDP on loopback only (one host; the default, and what the tests use:
                          nothing leaves 127.0.0.1)
       tauguard_network : UDP on every interface (containers, several hosts)
     No shared memory anywhere: neither the SHM transport nor data sharing. Both lock
     interprocess mutexes in shared memory; a process killed while it holds one (kill -9, a
     crash) leaves it locked, and its peers then block in write() and abort with
     boost::interprocess_exception "owner died without unlocking?" (seen here: the bridge
     aborted after the controller was killed). A control system must outlive any one of its
     processes, so every endpoint below sets data_sharing OFF. Measured on the 2-core test
     machine, the UDP loopback round trip is within the noise of data sharing, and faster
     than the SHM transport without data sharing.
     Endpoint profiles are named after the topic. Deadlines are 3 control periods (3 ms),
     checked by tauguard from the gaps between samples (see deadline.<topic> below):
     one period is missed by scheduling jitter alone on a loaded machine, and the bridge's
     watchdog, not the deadline, decides on safe torque.
     Socket buffers: 2 MB (the kernel caps them at net.core.rmem_max / wmem_max). The default
     ~200 kB receive buffer overflows when a reader is descheduled for a few tens of ms on a
     loaded machine (seen as RcvbufErrors in /proc/net/snmp), and best-effort samples are lost. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tauguard_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>tauguard_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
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

    <!-- High-rate control streams: best effort, keep last 1; deadline 3 ms, checked by tauguard
         (the profiles deadline.<topic> below), not by Fast DDS. -->
    <data_writer profile_name="joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_reader>
    <data_writer profile_name="torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_reader>
    <data_writer profile_name="contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_writer>
    <data_reader profile_name="contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
      </qos>
    </data_reader>

    <!-- The control streams' deadline, 3 ms: read by tauguard's endpoints
         (services/dds/endpoints.hpp), which count a gap of g > 3 ms between samples as
         floor(g / 3 ms) missed deadlines (services/latency/gap_deadline.hpp). Not given to Fast
         DDS: its deadline timer is restarted on every sample written and received and wakes the
         event thread each time; measured on the 2-core machine, the Fast DDS ping-pong's round
         trip p50 went from ~230 us with the deadline QoS to ~130 us without (docs/latency.md). -->
    <data_writer profile_name="deadline.joint_state">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_writer>
    <data_writer profile_name="deadline.torque_command">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_writer>
    <data_writer profile_name="deadline.contact_pairs">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_writer>
    <data_reader profile_name="deadline.joint_state">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_reader>
    <data_reader profile_name="deadline.torque_command">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_reader>
    <data_reader profile_name="deadline.contact_pairs">
      <qos><deadline><period><sec>0</sec><nanosec>3000000</nanosec></period></deadline></qos>
    </data_reader>

    <!-- Targets and configuration: reliable. -->
    <data_writer profile_name="task_target">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="task_target">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
    <!-- obstacles (issue 14, docs/obstacles.md): each sample is one source's complete set,
         replacing its previous one. Reliable (a lost set would leave a stale one until its
         lifetime ends), volatile (a late joiner waits for the next set rather than taking a
         set whose age it cannot know), keep last 1 per writer; the reader keeps 16 so that
         several sources (one writer each, one unkeyed instance) never overwrite each other
         before the receive callback has taken them. -->
    <data_writer profile_name="obstacles">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="obstacles">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <data_writer profile_name="robot_description">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="robot_description">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Monitoring: best effort, a little history so a slow monitor drops nothing at 1 Hz. -->
    <data_writer profile_name="controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_reader>
    <data_writer profile_name="latency_report">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="latency_report">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>
    <!-- The observers' partition (services/dds/observer_copy.hpp, docs/dds.md "Observers"):
         the control processes publish a copy of each 1 kHz stream here, off their loop, and
         the monitor, the viewer and the recorder read it here. The partition keeps the two
         apart: a reader in it never matches a control writer (the control partition is the
         default, empty one), so an observer costs the loop no send. The profile "observers"
         gives the observers' publisher and subscriber their partition; "observer.<topic>" are
         the copies' writers (best effort, a history as deep as one batch of copies). -->
    <data_writer profile_name="observers">
      <qos><partition><names><name>tauguard_observers</name></names></partition></qos>
    </data_writer>
    <data_reader profile_name="observers">
      <qos><partition><names><name>tauguard_observers</name></names></partition></qos>
    </data_reader>
    <!-- The deferred partition (participant.hpp, docs/dds.md "The collision server's states"):
         the bridge writes each joint_state here once its command is in (real time; lockstep:
         at once), for the readers off the critical path: the collision server and an obstacle
         source's simulation clock. The loop's joint_state writer then has the controller's
         reader alone, and the controller gets its state one send sooner. The writer and the
         readers take the QoS of the profile "joint_state". -->
    <data_writer profile_name="deferred">
      <qos><partition><names><name>tauguard_deferred</name></names></partition></qos>
    </data_writer>
    <data_reader profile_name="deferred">
      <qos><partition><names><name>tauguard_deferred</name></names></partition></qos>
    </data_reader>
    <data_writer profile_name="observer.joint_state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <data_writer profile_name="observer.torque_command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <data_writer profile_name="observer.contact_pairs">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <data_writer profile_name="observer.controller_status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos><data_sharing><kind>OFF</kind></data_sharing><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
    <!-- The monitor counts every sample of the control streams: same QoS, deeper history
         (a keep-last-1 reader polled by a slower loop would report its own overwrites as loss),
         and no data sharing (as everywhere; see the top). -->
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
