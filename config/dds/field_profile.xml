<?xml version="1.0" encoding="UTF-8"?>
<!--
  Tandem's field profile: for real vehicles on a real network. Opt-in only:
  a node uses it when its YAML says  dds: {profile: field}  (or a custom file
  with dds.field_profile_file / dds.field_profile_name).

  It opens UDP on the interfaces listed below and uses multicast discovery,
  plus shared memory between processes on one computer. Edit the whitelist to
  the vehicle network's interface addresses (e.g. the radio link) before use;
  an empty whitelist would mean every interface.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>tandem_field_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>192.0.2.10</address> <!-- placeholder (TEST-NET-1): put the vehicle link's address here -->
      </interfaceWhiteList>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>tandem_field_shm</transport_id>
      <type>SHM</type>
      <segment_size>33554432</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="tandem_field_participant">
    <rtps>
      <userTransports>
        <transport_id>tandem_field_shm</transport_id>
        <transport_id>tandem_field_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>3</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
