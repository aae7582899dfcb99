/* Entry points of the subcommands, one cmd_<name>.c each. */
#ifndef GLISSANDO_COMMANDS_H
#define GLISSANDO_COMMANDS_H

int cmd_simulate(int argc, char **argv);
extern const char cmd_simulate_usage[];
int cmd_extract(int argc, char **argv);
extern const char cmd_extract_usage[];
int cmd_render(int argc, char **argv);
extern const char cmd_render_usage[];
int cmd_plot(int argc, char **argv);
extern const char cmd_plot_usage[];
int cmd_import_contours(int argc, char **argv);
extern const char cmd_import_contours_usage[];
int cmd_analyze(int argc, char **argv);
extern const char cmd_analyze_usage[];

int cmd_invert(int argc, char **argv);
extern const char cmd_invert_usage[];
int cmd_verify(int argc, char **argv);
extern const char cmd_verify_usage[];

#endif
