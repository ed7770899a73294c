<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS discovery for the processes the launcher starts (`motoabs run`, and `motoabs paper`
  through the graph). The launcher points FASTRTPS_DEFAULT_PROFILES_FILE here unless it or
  FASTDDS_DEFAULT_PROFILES_FILE is set already; other RMWs ignore it. A participant announces
  itself every 0.5 s instead of Fast DDS's 3 s, and twenty times at 0.1 s when it starts: the
  launcher's match with the plant otherwise came one 3 s announcement late in about one run of
  five here (the plant holds tick 0 until the launcher listens); with this file, no late start
  in 26 runs (README, "Typed contracts").
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="motoabs_participant" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>20</count>
            <period><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
