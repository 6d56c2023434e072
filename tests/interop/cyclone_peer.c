/* A DDS program of another vendor, for the interoperability tests: Eclipse Cyclone DDS (Debian's
 * cyclonedds-dev), its types compiled by Cyclone's idlc from the IDL files beside this one. It
 * knows nothing of jointblocks but those IDL files and the topic names of docs/distribution.md.
 *
 *   cyclone_peer joint-states DOMAIN TOPIC
 *     Reads sensor_msgs/msg/JointState on TOPIC (reliable, volatile, as `ros2 topic echo` does)
 *     until SIGTERM, then prints what it received: "samples N", "names A B ...", "last P1 P2 ..."
 *     (the last sample's positions, %.17g).
 *   cyclone_peer echo DOMAIN PARTITION SYSTEM VALUE
 *     Publishes VALUE (one LREAL) on the system's PUBLISH/SUBSCRIBE ID "setpoint" every 100 ms and
 *     prints "answer X" for the first LREAL that arrives on the ID "answer" (exit 0), or
 *     "no answer" after 60 s (exit 1).
 *
 * Every participant keeps to loopback as jb's do by default: unicast discovery to 127.0.0.1, no
 * multicast. */
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bus_message.h"
#include "dds/dds.h"
#include "joint_state.h"

static volatile sig_atomic_t stop_requested = 0;
static void on_sigterm(int s) {
  (void)s;
  stop_requested = 1;
}

static const char* kLoopback =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>63"
    "</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "</Domain></CycloneDDS>";

static dds_entity_t participant_on(const char* domain) {
  setenv("CYCLONEDDS_URI", kLoopback, 1);
  const dds_entity_t p = dds_create_participant((dds_domainid_t)atoi(domain), NULL, NULL);
  if (p < 0) {
    fprintf(stderr, "cyclone_peer: dds_create_participant: %s\n", dds_strretcode(-p));
    exit(2);
  }
  return p;
}

static void sleep_ms(long ms) {
  struct timespec t = {ms / 1000, (ms % 1000) * 1000000L};
  nanosleep(&t, NULL);
}

static int read_joint_states(const char* domain, const char* topic_name) {
  const dds_entity_t p = participant_on(domain);
  const dds_entity_t topic =
      dds_create_topic(p, &sensor_msgs_msg_dds__JointState__desc, topic_name, NULL, NULL);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t reader = dds_create_reader(p, topic, q, NULL);
  dds_delete_qos(q);
  if (topic < 0 || reader < 0) {
    fprintf(stderr, "cyclone_peer: cannot create the reader of %s\n", topic_name);
    return 2;
  }
  fprintf(stderr, "cyclone_peer: reading %s\n", topic_name);
  long samples = 0;
  char names[4096] = "";
  char last[4096] = "";
  int drained = 0;
  for (int waited_ms = 0; waited_ms < 300000; waited_ms += 10) {
    void* buf[1] = {NULL};
    dds_sample_info_t info[1];
    int n;
    while ((n = dds_take(reader, buf, info, 1, 1)) > 0) {
      const sensor_msgs_msg_dds__JointState_* m = buf[0];
      if (info[0].valid_data) {
        ++samples;
        names[0] = last[0] = '\0';
        for (uint32_t i = 0; i < m->name._length; ++i) {
          strncat(names, i ? " " : "", sizeof names - strlen(names) - 1);
          strncat(names, m->name._buffer[i], sizeof names - strlen(names) - 1);
        }
        for (uint32_t i = 0; i < m->position._length; ++i) {
          char v[40];
          snprintf(v, sizeof v, "%s%.17g", i ? " " : "", m->position._buffer[i]);
          strncat(last, v, sizeof last - strlen(last) - 1);
        }
      }
      dds_return_loan(reader, buf, n);
      buf[0] = NULL;
    }
    if (stop_requested && ++drained > 30) break; /* 300 ms more for what is on its way */
    sleep_ms(10);
  }
  printf("samples %ld\nnames %s\nlast %s\n", samples, names, last);
  fflush(stdout);
  dds_delete(p);
  return 0;
}

static int echo(const char* domain, const char* partition, const char* system, double value) {
  const dds_entity_t p = participant_on(domain);
  dds_qos_t* pq = dds_create_qos();
  dds_qset_partition1(pq, partition);
  const dds_entity_t publisher = dds_create_publisher(p, pq, NULL);
  const dds_entity_t subscriber = dds_create_subscriber(p, pq, NULL);
  dds_delete_qos(pq);
  char out_name[512], in_name[512];
  snprintf(out_name, sizeof out_name, "jb/%s/pub/setpoint", system);
  snprintf(in_name, sizeof in_name, "jb/%s/pub/answer", system);
  const dds_entity_t out_topic =
      dds_create_topic(p, &jointblocks_msg_Bytes_8208_desc, out_name, NULL, NULL);
  const dds_entity_t in_topic =
      dds_create_topic(p, &jointblocks_msg_Bytes_8208_desc, in_name, NULL, NULL);
  /* The bus's own QoS: best effort, volatile, keep last. */
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 8);
  const dds_entity_t writer = dds_create_writer(publisher, out_topic, q, NULL);
  const dds_entity_t reader = dds_create_reader(subscriber, in_topic, q, NULL);
  dds_delete_qos(q);
  if (writer < 0 || reader < 0) {
    fprintf(stderr, "cyclone_peer: cannot create the writer or the reader\n");
    return 2;
  }
  /* origin (this program's 64-bit id: any but the receiver's own), token 0, then the one value
   * as the bus carries a PUBLISH's values: its type's name (a length byte, then the name) and its
   * wire form (an LREAL: 8 bytes, little-endian). */
  uint8_t bytes[30];
  const uint64_t origin = 0x43796c6f6e650001ull, token = 0;
  memcpy(bytes, &origin, 8);
  memcpy(bytes + 8, &token, 8);
  bytes[16] = 5;
  memcpy(bytes + 17, "LREAL", 5);
  memcpy(bytes + 22, &value, 8);
  jointblocks_msg_Bytes_8208 m;
  memset(&m, 0, sizeof m);
  m.data._length = m.data._maximum = sizeof bytes;
  m.data._buffer = bytes;
  m.data._release = false;
  for (int waited_ms = 0; waited_ms < 60000; waited_ms += 100) {
    ++m.sequence;
    dds_write(writer, &m);
    for (int i = 0; i < 10; ++i) {
      void* buf[1] = {NULL};
      dds_sample_info_t info[1];
      int n;
      while ((n = dds_take(reader, buf, info, 1, 1)) > 0) {
        const jointblocks_msg_Bytes_8208* a = buf[0];
        if (info[0].valid_data && a->data._length == 30 && a->data._buffer[16] == 5 &&
            memcmp(a->data._buffer + 17, "LREAL", 5) == 0) {
          double answer;
          memcpy(&answer, a->data._buffer + 22, 8);
          printf("answer %.17g\n", answer);
          fflush(stdout);
          dds_return_loan(reader, buf, n);
          dds_delete(p);
          return 0;
        }
        dds_return_loan(reader, buf, n);
        buf[0] = NULL;
      }
      sleep_ms(10);
    }
  }
  printf("no answer\n");
  dds_delete(p);
  return 1;
}

int main(int argc, char** argv) {
  signal(SIGTERM, on_sigterm);
  if (argc == 4 && strcmp(argv[1], "joint-states") == 0)
    return read_joint_states(argv[2], argv[3]);
  if (argc == 6 && strcmp(argv[1], "echo") == 0)
    return echo(argv[2], argv[3], argv[4], strtod(argv[5], NULL));
  fprintf(stderr,
          "usage: cyclone_peer joint-states DOMAIN TOPIC\n"
          "       cyclone_peer echo DOMAIN PARTITION SYSTEM VALUE\n");
  return 2;
}
