/* A secure Cyclone DDS peer for quartic_gait's SROS2 interop test (tests/secure_cyclone.rs).
 *
 * Security comes entirely from CYCLONEDDS_URI (a <Security> block, DDS Security 1.1 builtin
 * plugins), so this program is the same secured or not. It runs for a bounded time and prints
 * one line per event and a final RESULT line that the test parses.
 *
 *   secure_peer ros DOMAIN SECONDS CMD_VEL_X
 *     subscribes rt/leg_force (WrenchStamped), rt/gait_events (GaitEvent) and rt/gait_state
 *     (GaitState: its commanded_speed shows whether our cmd_vel took effect), publishes
 *     rt/cmd_vel (Twist, linear.x = CMD_VEL_X) every 50 ms once a reader matched. A peer
 *     without a grant for a topic gets "Not Allowed By Security" creating it: it then goes on
 *     without that reader or writer and says so (NOGRANT lines), so the test sees the refusal.
 *   secure_peer shapes DOMAIN SECONDS
 *     subscribes "Square" (ShapeType) and publishes "Circle": the probe against RustDDS's
 *     shapes_demo, for the crypto interop alone.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dds/dds.h"
#include "ros_types.h"

/* An entity the peer's permissions may not grant: report the refusal, go on without it. */
static dds_entity_t soft (dds_entity_t e, const char *what)
{
  if (e >= 0)
    return e;
  printf ("NOGRANT %s: %s\n", what, dds_strretcode (-e));
  return 0;
}
#define SOFT(e, what) soft ((e), (what))
#define CHECK(e, what) do { if ((e) < 0) { fprintf (stderr, "%s: %s\n", what, dds_strretcode (-(e))); exit (3); } } while (0)

static dds_qos_t *ros_qos (void)
{
  /* rclcpp's default (and quartic_gait's) QoS for these topics: reliable, volatile, keep last. */
  dds_qos_t *q = dds_create_qos ();
  dds_qset_reliability (q, DDS_RELIABILITY_RELIABLE, DDS_MSECS (100));
  dds_qset_history (q, DDS_HISTORY_KEEP_LAST, 10);
  return q;
}

int main (int argc, char **argv)
{
  if (argc < 4) { fprintf (stderr, "usage: %s ros|shapes DOMAIN SECONDS [CMD_VEL_X]\n", argv[0]); return 2; }
  const int shapes = strcmp (argv[1], "shapes") == 0;
  const dds_domainid_t domain = (dds_domainid_t) atoi (argv[2]);
  const double seconds = atof (argv[3]);
  const double cmd_x = argc > 4 ? atof (argv[4]) : 0.0;

  dds_entity_t pp = dds_create_participant (domain, NULL, NULL);
  CHECK (pp, "create_participant");
  dds_qos_t *q = ros_qos ();
  dds_entity_t rd1, rd2 = 0, rd3 = 0, wr;
  if (shapes) {
    dds_entity_t t_sq = dds_create_topic (pp, &ShapeType_desc, "Square", NULL, NULL);
    CHECK (t_sq, "create_topic Square");
    dds_entity_t t_ci = dds_create_topic (pp, &ShapeType_desc, "Circle", NULL, NULL);
    CHECK (t_ci, "create_topic Circle");
    rd1 = dds_create_reader (pp, t_sq, q, NULL);
    wr = dds_create_writer (pp, t_ci, q, NULL);
  } else {
    dds_entity_t t_lf = dds_create_topic (pp, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/leg_force", NULL, NULL);
    dds_entity_t t_ge = dds_create_topic (pp, &quartic_gait_msg_dds__GaitEvent__desc, "rt/gait_events", NULL, NULL);
    dds_entity_t t_gs = dds_create_topic (pp, &quartic_gait_msg_dds__GaitState__desc, "rt/gait_state", NULL, NULL);
    dds_entity_t t_cv = dds_create_topic (pp, &geometry_msgs_msg_dds__Twist__desc, "rt/cmd_vel", NULL, NULL);
    rd1 = SOFT (t_lf, "topic rt/leg_force") ? SOFT (dds_create_reader (pp, t_lf, q, NULL), "reader rt/leg_force") : 0;
    rd2 = SOFT (t_ge, "topic rt/gait_events") ? SOFT (dds_create_reader (pp, t_ge, q, NULL), "reader rt/gait_events") : 0;
    rd3 = SOFT (t_gs, "topic rt/gait_state") ? SOFT (dds_create_reader (pp, t_gs, q, NULL), "reader rt/gait_state") : 0;
    wr = SOFT (t_cv, "topic rt/cmd_vel") ? SOFT (dds_create_writer (pp, t_cv, q, NULL), "writer rt/cmd_vel") : 0;
  }
  if (shapes) {
    CHECK (rd1, "create_reader");
    CHECK (wr, "create_writer");
  }
  dds_delete_qos (q);
  printf ("READY\n"); fflush (stdout);

  long n1 = 0, n2 = 0, n3 = 0, sent = 0; int matched = 0;
  double last_fz = 0.0, speed0 = -1.0, speed = -1.0; int last_kind = -1;
  const dds_time_t end = dds_time () + (dds_time_t) (seconds * 1e9);
  dds_time_t next_pub = dds_time ();
  while (dds_time () < end) {
    void *buf[8] = { NULL }; dds_sample_info_t si[8]; dds_return_t n;
    n = rd1 ? dds_take (rd1, buf, si, 8, 8) : 0;
    for (int i = 0; i < n; i++) if (si[i].valid_data) {
      if (n1 == 0) printf ("FIRST %s\n", shapes ? "Square" : "leg_force");
      n1++;
      if (!shapes) last_fz = ((geometry_msgs_msg_dds__WrenchStamped_ *) buf[i])->wrench.force.z;
    }
    if (n > 0) dds_return_loan (rd1, buf, n);
    if (rd2) {
      void *b2[8] = { NULL };
      n = dds_take (rd2, b2, si, 8, 8);
      for (int i = 0; i < n; i++) if (si[i].valid_data) {
        n2++; last_kind = ((quartic_gait_msg_dds__GaitEvent_ *) b2[i])->kind;
        if (n2 == 1) printf ("FIRST gait_events kind=%d\n", last_kind);
      }
      if (n > 0) dds_return_loan (rd2, b2, n);
    }
    if (rd3) {
      void *b3[64] = { NULL }; dds_sample_info_t si3[64];
      n = dds_take (rd3, b3, si3, 64, 64);
      for (int i = 0; i < n; i++) if (si3[i].valid_data) {
        speed = ((quartic_gait_msg_dds__GaitState_ *) b3[i])->commanded_speed;
        if (n3++ == 0) { speed0 = speed; printf ("FIRST gait_state commanded_speed=%g\n", speed); }
      }
      if (n > 0) dds_return_loan (rd3, b3, n);
    }
    dds_publication_matched_status_t pm;
    if (wr && dds_get_publication_matched_status (wr, &pm) == 0 && pm.current_count > 0) {
      if (!matched) { matched = 1; printf ("MATCHED %s\n", shapes ? "Circle" : "cmd_vel"); }
      if (dds_time () >= next_pub) {
        dds_return_t r;
        if (shapes) {
          ShapeType s = { .color = "ORANGE", .x = (int32_t) (sent % 200), .y = 77, .shapesize = 30 };
          r = dds_write (wr, &s);
        } else {
          geometry_msgs_msg_dds__Twist_ t = { .linear = { cmd_x, 0, 0 }, .angular = { 0, 0, 0 } };
          r = dds_write (wr, &t);
        }
        if (r == 0) sent++;
        next_pub = dds_time () + DDS_MSECS (50);
      }
    }
    fflush (stdout);
    dds_sleepfor (DDS_MSECS (10));
  }
  dds_subscription_matched_status_t sm1 = { 0 };
  if (rd1) (void) dds_get_subscription_matched_status (rd1, &sm1);
  printf ("RESULT reader_matched=%u received1=%ld received2=%ld received3=%ld last_force_z=%g last_kind=%d first_speed=%g last_speed=%g writer_matched=%d sent=%ld\n",
          sm1.total_count, n1, n2, n3, last_fz, last_kind, speed0, speed, matched, sent);
  fflush (stdout);
  dds_delete (pp);
  return 0;
}
