<?xml version="1.0" encoding="UTF-8" ?>
<!-- SEAL-V2X Fast DDS profile: shared memory only (RSU and vehicle on the same host, no network).
     Use with the scenario's transport: profile (bypasses the channel shim: no bps_wire), e.g.
     dds: {profiles_file: deploy/profiles/shm.xml, profile: seal-shm}. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>seal_shm</transport_id>
        <type>SHM</type>
        <segment_size>67108864</segment_size>
        <maxMessageSize>16777216</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="seal-shm" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>seal_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
