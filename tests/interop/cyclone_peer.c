/* A peer of another DDS vendor (Eclipse Cyclone DDS, from Debian) on the cell's domain, with
 * the types compiled by Cyclone's idlc from idl/cell.idl: what a user's own tool would be.
 *
 *   cyclone_peer DOMAIN read SECONDS
 *     prints, as lines "topic field=value ...", the first wrench, robot state and task status
 *     it receives from the cell, then exits 0; 1 if one of them did not come within SECONDS.
 *   cyclone_peer DOMAIN move TASK_ID X Y Z THETA SECONDS
 *     writes a TaskRequest starting a "move" task once cell-force's reader is matched, then
 *     prints the task's final status ("status id=.. state=.. reason=.."); exits 0 if it
 *     succeeded, 1 if it ended otherwise or did not end within SECONDS.
 * Discovery: the loopback, unicast (CYCLONEDDS_URI, set by the test). */
#include <dds/dds.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cell.h"

static double now_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* late_joiner: reliable and transient local, as the cell's status writers offer, so the
 * latest sample written before this reader existed is delivered too */
static dds_entity_t reader_of(dds_entity_t p, const dds_topic_descriptor_t* desc, const char* name, int late_joiner) {
  const dds_entity_t topic = dds_create_topic(p, desc, name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cyclone_peer: topic %s: %s\n", name, dds_strretcode(topic));
    exit(2);
  }
  dds_qos_t* qos = dds_create_qos();
  if (late_joiner) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  const dds_entity_t reader = dds_create_reader(p, topic, qos, NULL);
  dds_delete_qos(qos);
  return reader;
}

static const char* state_name(cell_msg_TaskState s) {
  static const char* const names[] = {"IDLE", "RUNNING", "SUCCEEDED", "FAILED", "ABORTED", "REJECTED"};
  return (unsigned)s < 6 ? names[s] : "?";
}

static int read_cell(dds_entity_t p, double seconds) {
  const dds_entity_t wrenches = reader_of(p, &cell_msg_Wrench_desc, "cell/sensor/wrench", 0);
  const dds_entity_t states = reader_of(p, &cell_msg_RobotState_desc, "cell/robot/state", 0);
  const dds_entity_t statuses = reader_of(p, &cell_msg_TaskStatus_desc, "cell/task/status", 1);
  int got_wrench = 0, got_state = 0, got_status = 0;
  const double until = now_s() + seconds;
  while ((!got_wrench || !got_state || !got_status) && now_s() < until) {
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    if (!got_wrench) {
      cell_msg_Wrench w;
      samples[0] = &w;
      if (dds_take(wrenches, samples, &info, 1, 1) > 0 && info.valid_data) {
        printf("wrench seq=%llu flags=%u fx=%.9g fy=%.9g fz=%.9g\n", (unsigned long long)w.header.seq, w.flags,
               w.force[0], w.force[1], w.force[2]);
        got_wrench = 1;
      }
    }
    if (!got_state) {
      cell_msg_RobotState s;
      samples[0] = &s;
      if (dds_take(states, samples, &info, 1, 1) > 0 && info.valid_data) {
        printf("state seq=%llu mode=%d x=%.9g y=%.9g z=%.9g theta=%.9g\n", (unsigned long long)s.header.seq,
               (int)s.mode, s.pose[0], s.pose[1], s.pose[2], s.pose[3]);
        got_state = 1;
      }
    }
    if (!got_status) {
      cell_msg_TaskStatus* st = cell_msg_TaskStatus__alloc();
      samples[0] = st;
      if (dds_take(statuses, samples, &info, 1, 1) > 0 && info.valid_data) {
        printf("status id=%u state=%s ready=%d\n", st->task_id, state_name(st->state), (int)st->ready);
        got_status = 1;
      }
      cell_msg_TaskStatus_free(st, DDS_FREE_ALL);
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  fflush(stdout);
  if (!got_wrench) fprintf(stderr, "cyclone_peer: no wrench from the cell within %.0f s\n", seconds);
  if (!got_state) fprintf(stderr, "cyclone_peer: no robot state from the cell within %.0f s\n", seconds);
  if (!got_status) fprintf(stderr, "cyclone_peer: no task status from the cell within %.0f s\n", seconds);
  return got_wrench && got_state && got_status ? 0 : 1;
}

static int move(dds_entity_t p, uint32_t id, const double goal[4], double seconds) {
  const dds_entity_t statuses = reader_of(p, &cell_msg_TaskStatus_desc, "cell/task/status", 1);
  const dds_entity_t topic = dds_create_topic(p, &cell_msg_TaskRequest_desc, "cell/task/request", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 16);
  const dds_entity_t writer = dds_create_writer(p, topic, qos, NULL);
  dds_delete_qos(qos);
  if (writer < 0) {
    fprintf(stderr, "cyclone_peer: writer: %s\n", dds_strretcode(writer));
    return 2;
  }
  const double until = now_s() + seconds;
  /* a sample written before cell-force's reader matches is lost (volatile) */
  dds_publication_matched_status_t matched = {0};
  while (matched.current_count == 0 && now_s() < until) {
    dds_get_publication_matched_status(writer, &matched);
    dds_sleepfor(DDS_MSECS(10));
  }
  if (matched.current_count == 0) {
    fprintf(stderr, "cyclone_peer: cell-force's request reader not matched within %.0f s\n", seconds);
    return 1;
  }
  static const char* const names[] = {"x", "y", "z", "theta", "speed"};
  cell_msg_Parameter params[5];
  for (int i = 0; i < 5; ++i) {
    memset(params[i].name, 0, sizeof params[i].name);
    strncpy(params[i].name, names[i], sizeof params[i].name - 1);
    params[i].value = i < 4 ? goal[i] : 0.02;
  }
  cell_msg_TaskRequest r;
  memset(&r, 0, sizeof r);
  r.task_id = id;
  r.action = cell_msg_TASK_START;
  strncpy(r.strategy, "move", sizeof r.strategy - 1);
  r.parameters._buffer = params;
  r.parameters._length = r.parameters._maximum = 5;
  r.parameters._release = false;
  const dds_return_t rc = dds_write(writer, &r);
  if (rc != DDS_RETCODE_OK) {
    fprintf(stderr, "cyclone_peer: write: %s\n", dds_strretcode(rc));
    return 2;
  }
  while (now_s() < until) {
    cell_msg_TaskStatus* st = cell_msg_TaskStatus__alloc();
    void* samples[1] = {st};
    dds_sample_info_t info;
    while (dds_take(statuses, samples, &info, 1, 1) > 0) {
      if (info.valid_data && st->task_id == id && st->state >= cell_msg_TASK_SUCCEEDED) {
        printf("status id=%u state=%s reason=%s\n", st->task_id, state_name(st->state), st->reason);
        fflush(stdout);
        const int ok = st->state == cell_msg_TASK_SUCCEEDED;
        cell_msg_TaskStatus_free(st, DDS_FREE_ALL);
        return ok ? 0 : 1;
      }
    }
    cell_msg_TaskStatus_free(st, DDS_FREE_ALL);
    dds_sleepfor(DDS_MSECS(5));
  }
  fprintf(stderr, "cyclone_peer: task %u did not end within %.0f s\n", id, seconds);
  return 1;
}

int main(int argc, char** argv) {
  if (argc < 3 || (strcmp(argv[2], "read") != 0 && strcmp(argv[2], "move") != 0) ||
      (strcmp(argv[2], "read") == 0 && argc != 4) || (strcmp(argv[2], "move") == 0 && argc != 9)) {
    fprintf(stderr, "usage: cyclone_peer DOMAIN read SECONDS | cyclone_peer DOMAIN move TASK_ID X Y Z THETA SECONDS\n");
    return 2;
  }
  const dds_entity_t p = dds_create_participant((dds_domainid_t)atoi(argv[1]), NULL, NULL);
  if (p < 0) {
    fprintf(stderr, "cyclone_peer: participant: %s\n", dds_strretcode(p));
    return 2;
  }
  int rc;
  if (strcmp(argv[2], "read") == 0) {
    rc = read_cell(p, atof(argv[3]));
  } else {
    const double goal[4] = {atof(argv[4]), atof(argv[5]), atof(argv[6]), atof(argv[7])};
    rc = move(p, (uint32_t)strtoul(argv[3], NULL, 10), goal, atof(argv[8]));
  }
  dds_delete(p);
  return rc;
}
