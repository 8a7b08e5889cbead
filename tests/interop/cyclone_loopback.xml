<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS 0.10 on Tandem's loopback-only profile: unicast discovery on
  127.0.0.1, no multicast. Used as CYCLONEDDS_URI=file://<this file>.
  Cyclone 0.10 binds its receive sockets to 0.0.0.0 whatever the interface
  named here, so the suite runs it only inside a network namespace that has
  nothing but loopback (unshare -n; docs/cyclone_dds.md).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Fast DDS's participants take ids 0, 1, 2, ...: the ports of these
           indices on 127.0.0.1 are where Cyclone sends its announcements. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
