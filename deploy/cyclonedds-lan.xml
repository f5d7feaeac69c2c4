<?xml version="1.0" encoding="UTF-8"?>
<!--
  apprentice: LAN profile for a cluster on one broadcast domain.
  Discovery by multicast on the interface named below (edit "eth0" to your cluster NIC), so
  actors on any host find the replay server and learner without a peer list. Use it with
  CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-lan.xml on every host. Never used by tests.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>default</ParticipantIndex>
    </Discovery>
    <Internal>
      <!-- Large weights and sample replies: bigger socket buffers avoid retransmit storms. -->
      <SocketReceiveBufferSize min="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
