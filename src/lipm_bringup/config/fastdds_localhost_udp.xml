<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile of the walk's processes: this machine only, over UDPv4 on 127.0.0.1, with no
  shared-memory (SHM) transport.

  Why: with Fast DDS 2.14 (ROS 2 Jazzy), the first message a participant sends to another
  participant's SHM port opens that port and checks it (SharedMemGlobal::Port::healthy_check).
  On a healthy but idle port the first check can fail and the thread sleeps
  healthy_check_timeout_ms / 3 = 333 ms before it checks again, while it holds the participant's
  send mutex (RTPSParticipantImpl::m_send_resources_mutex_). Every other send of the process
  waits for that mutex: a 200 Hz publish() (walk_target, joint_states) blocks for about 333 ms,
  and a receive thread that has to answer a heartbeat blocks as well. This happens about
  0.3-3 s after any ROS process joins the domain (eProsima/Fast-DDS#6535). Over UDP a send never
  opens a port.

  Use (every process of the graph; walk_demo sets both variables itself):
    ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT
    FASTRTPS_DEFAULT_PROFILES_FILE=$(ros2 pkg prefix lipm_bringup)/share/lipm_bringup/config/fastdds_localhost_udp.xml
  SYSTEM_DEFAULT because under LOCALHOST rmw_fastrtps installs its own SHM + UDPv4 transports
  over any profile; discovery still stays on this machine (unicast to 127.0.0.1, no multicast).
  FASTRTPS_ because Fast DDS 2.14 does not read FASTDDS_DEFAULT_PROFILES_FILE.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_localhost</transport_id>
        <type>UDPv4</type>
        <!-- participants per host reached by the initial-peer discovery (rmw's LOCALHOST value) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lipm_localhost_udp" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>udp_localhost</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
