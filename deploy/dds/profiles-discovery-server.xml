<?xml version="1.0" encoding="UTF-8" ?>
<!--
  QoS of the cell with its processes on several hosts of a network WITHOUT multicast: discovery
  goes through a Fast DDS discovery server, then data flows by unicast between the hosts.

  Every service is a CLIENT of one server, started on a host of the cell network with

    fastdds discovery -i 0 -l CELL_DISCOVERY_SERVER_ADDRESS -p 11811

  Server id 0 has the GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41 (server id N puts N in
  the third byte, 44.53.0N.5f...; keep -i and the prefix below in step). The server listens on
  CELL_DISCOVERY_SERVER_ADDRESS, UDP port 11811 (-p; the port below must match). The domain
  id does not separate cells under a discovery server: one server (address and port) per cell.

  UDPv4 only, no shared memory, data sharing OFF on every writer and reader, one interface
  (interfaceWhiteList), as in profiles-udp.xml. Fast DDS 2.9 does not expand environment
  variables in XML, so this file is a template: copy it per host and replace
  CELL_HOST_ADDRESS (this host's IPv4 address on the cell network) and
  CELL_DISCOVERY_SERVER_ADDRESS (the server's), e.g.

    sed -e 's/CELL_HOST_ADDRESS/192.168.10.21/' -e 's/CELL_DISCOVERY_SERVER_ADDRESS/192.168.10.20/' \
        profiles-discovery-server.xml > /etc/cell/profiles.xml
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_cell</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>CELL_HOST_ADDRESS</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="cell_participant">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>udp_cell</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>CELL_DISCOVERY_SERVER_ADDRESS</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <!-- a dead process (or a cut link) is noticed within 3 s rather than 20 s -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- 1 kHz data: best effort, newest wins; consumers check freshness by the stamps -->
    <data_writer profile_name="stream_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="stream_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <data_writer profile_name="command_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="command_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- task requests: reliable but volatile, so that a restarted controller never
         replays an old request -->
    <data_writer profile_name="request_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="request_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- task status: late joiners receive the latest one -->
    <data_writer profile_name="status_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="status_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
