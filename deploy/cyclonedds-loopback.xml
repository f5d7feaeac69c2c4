<?xml version="1.0" encoding="UTF-8"?>
<!--
  apprentice: loopback-only Cyclone DDS profile.
  Used by every test, every benchmark and the default single-machine launch, and compiled into
  the binaries as the fallback when CYCLONEDDS_URI is unset. Traffic never leaves 127.0.0.1:
  only the loopback interface, multicast off, 127.0.0.1 the only discovery peer. Unicast
  discovery probes one port per participant index, so MaxAutoParticipantIndex bounds how many
  processes (actors + servers) one host can run: raise it for more than 120 processes.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
