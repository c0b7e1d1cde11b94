<launch>
  <!-- The planner and its LLM client. Include after memory.launch. -->
  <arg name="backend" default="policy" doc="policy, openai_responses or openai_chat"/>
  <arg name="expected_entities" default="0"
       doc="a known count of containers, checked against memory (0: unknown); never ends the mission"/>
  <arg name="skill_profile" default="default"/>
  <arg name="skills_file" default="$(find adm)/config/skills.yaml"
       doc="the skills' signatures and the primitive each runs; skill_executor reads the same"/>
  <arg name="static_memory" default="$(find adm)/config/static_memory.yaml"/>
  <arg name="base_url" default="https://api.openai.com"/>
  <arg name="model" default="gpt-5-mini"/>
  <arg name="dialect" default="auto"
       doc="structured output of the chat API: auto, openai, json_object_schema or json_object"/>
  <arg name="query_schema" default="true"
       doc="send each ask its query's own schema (querySchema): the ids, skills, stations and
            poses the validator accepts; false: config/plan.schema.json, for comparison"/>
  <arg name="output" default="screen"/>
  <arg name="api_key_file" default=""
       doc="file with the API key, mode 0600; keeps it out of roslaunch's log (which records
            the environment, OPENAI_API_KEY included)"/>

  <node pkg="adm" type="planner" name="planner" output="$(arg output)">
    <rosparam command="load" file="$(find adm)/config/planner.yaml"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="expected_entities" value="$(arg expected_entities)"/>
    <param name="skill_profile" value="$(arg skill_profile)"/>
    <param name="query_schema" value="$(arg query_schema)"/>
    <param name="static_memory" value="$(arg static_memory)"/>
    <param name="skills_file" value="$(arg skills_file)"/>
    <param name="plan_schema" value="$(find adm)/config/plan.schema.json"/>
  </node>

  <node pkg="adm" type="llm_client" name="llm_client" output="$(arg output)">
    <rosparam command="load" file="$(find adm)/config/llm_client.yaml"/>
    <param name="base_url" value="$(arg base_url)"/>
    <param name="model" value="$(arg model)"/>
    <param name="dialect" value="$(arg dialect)"/>
    <param name="plan_schema" value="$(find adm)/config/plan.schema.json"/>
    <param name="system_prompt" value="$(find adm)/config/llm_system_prompt.txt"/>
    <param name="api_key_file" value="$(arg api_key_file)"/>
    <param name="planner_backend" value="$(arg backend)"/>
  </node>
</launch>
