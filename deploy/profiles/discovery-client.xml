<?xml version="1.0" encoding="UTF-8" ?>
<!-- SEAL-V2X Fast DDS profile: UDPv4 only, CLIENT of the discovery server with id 0
     (`fastdds discovery -i 0 -l 198.18.0.1 -p 11811`; GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41).
     Use: FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/discovery-client.xml, or the scenario's
     dds: {profiles_file: deploy/profiles/discovery-client.xml, profile: seal-discovery-client}.
     198.18.0.1 is host 1 of deploy/netns/netns-up.sh; use your server's address for a real
     deployment. The scenario's discovery.mode server does the same without an XML file. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>seal_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="seal-discovery-client" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>seal_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
