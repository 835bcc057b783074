# The same plugin asked to switch compensation on, a parameter it does not have: a
# configuration error naming the plugin, the parameter and where (exit 1).
name: other_plugin_compensation
duration: 1.0
controller_config: tests/tools/scenario/files/joint_pd.yaml
compensation:
  - {t: 0.5, enabled: true}
