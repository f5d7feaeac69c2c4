<?xml version="1.0" encoding="UTF-8"?>
<!--
  apprentice: unicast profile for clouds and networks without multicast.
  Every host lists every other host as a peer (replace the example addresses with your
  hosts'). The interface is chosen automatically; pin it with <NetworkInterface name="..."/>
  if a host has several. Processes per host are bounded by MaxAutoParticipantIndex.
  Never used by tests: the multi-host test builds its own namespaces and profile.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="replay-host.example"/>
        <Peer address="learner-host.example"/>
        <Peer address="actor-host-1.example"/>
      </Peers>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
