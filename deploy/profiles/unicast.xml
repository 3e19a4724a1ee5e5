<?xml version="1.0" encoding="UTF-8" ?>
<!-- SEAL-V2X Fast DDS profile: UDPv4 only, discovery through unicast initial peers, no multicast.
     Use: FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/unicast.xml (default profile), or the
     scenario's  dds: {profiles_file: deploy/profiles/unicast.xml, profile: seal-unicast}.
     The peers below are the netns test hosts of deploy/netns/netns-up.sh (198.18.0.2 = RSU,
     198.18.0.3 = vehicle); put your hosts' addresses here for a real deployment.
     Precedence (agents/include/seal/agents/participant.hpp): the agents replace the transports
     with their own (the channel shim by default) unless the scenario says transport: profile;
     with discovery.mode auto they keep this profile's discovery settings. -->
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
    <participant profile_name="seal-unicast" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>seal_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <avoid_builtin_multicast>true</avoid_builtin_multicast>
          <!-- A unicast metatraffic locator (any address, well-known port) keeps Fast DDS from
               adding its default multicast discovery locator. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>198.18.0.2</address></udpv4></locator>
            <locator><udpv4><address>198.18.0.3</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
