<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration of the loop's channel (docs/multihost_dds.md): unicast
     discovery to a fixed list of peers, no multicast at all (this machine's loopback has none, and
     lab networks often block it). Select it with
       export CYCLONEDDS_URI=file://$PWD/launch_scripts/cyclonedds/unicast.xml
     Edit through the environment (Cyclone expands ${VAR:-default}):
       NCS_DDS_INTERFACE  the network interface (or its address) to use     default: lo
       NCS_DDS_SELF       this host's address, for the other processes here  default: 127.0.0.1
       NCS_DDS_PEER       the other host's address                           default: 127.0.0.1
     Each process is one participant; unicast discovery probes participant indices
     0..MaxAutoParticipantIndex on every peer, so that bounds the processes per host and domain
     (the paper run has 15 loop processes on one host).
     Cyclone's own threads on the loop's path (receive: recv, the only one with
     MultipleReceiveThreads off; delivery: dq.user, dq.builtins; timed events: tev) take their
     scheduling from
       NCS_DDS_THREAD_CLASS     realtime | timeshare | default (inherit the creating thread's)
       NCS_DDS_THREAD_PRIORITY  SCHED_FIFO priority 1..99 with realtime, else default
     Unset, both are "default". A loop node (runNode) that got its real-time priority sets them,
     when neither is set, to realtime and NCS_REALTIME_PRIORITY (default 50): Cyclone's receive
     and delivery threads run at the loop threads' priority (docs/multihost_dds.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${NCS_DDS_INTERFACE:-lo}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${NCS_DDS_SELF:-127.0.0.1}"/>
        <Peer address="${NCS_DDS_PEER:-127.0.0.1}"/>
      </Peers>
    </Discovery>
    <Threads>
      <Thread name="recv">
        <Scheduling>
          <Class>${NCS_DDS_THREAD_CLASS:-default}</Class>
          <Priority>${NCS_DDS_THREAD_PRIORITY:-default}</Priority>
        </Scheduling>
      </Thread>
      <Thread name="dq.user">
        <Scheduling>
          <Class>${NCS_DDS_THREAD_CLASS:-default}</Class>
          <Priority>${NCS_DDS_THREAD_PRIORITY:-default}</Priority>
        </Scheduling>
      </Thread>
      <Thread name="dq.builtins">
        <Scheduling>
          <Class>${NCS_DDS_THREAD_CLASS:-default}</Class>
          <Priority>${NCS_DDS_THREAD_PRIORITY:-default}</Priority>
        </Scheduling>
      </Thread>
      <Thread name="tev">
        <Scheduling>
          <Class>${NCS_DDS_THREAD_CLASS:-default}</Class>
          <Priority>${NCS_DDS_THREAD_PRIORITY:-default}</Priority>
        </Scheduling>
      </Thread>
    </Threads>
    <Internal>
      <!-- one receive thread, "recv", for every socket: its per-socket threads (recvUC, recvMC)
           cannot be named in Cyclone 0.10's Threads section -->
      <MultipleReceiveThreads>false</MultipleReceiveThreads>
    </Internal>
  </Domain>
</CycloneDDS>
