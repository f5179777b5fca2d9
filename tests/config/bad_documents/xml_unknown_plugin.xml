<?xml version="1.0" encoding="UTF-8"?>
<grainlab>
  <experiment>corpus_base</experiment>
  <materials>
    <sand>
      <E>70000000.0</E>
      <nu>0.3</nu>
      <density>2650</density>
      <restitution>0.5</restitution>
      <mu_s>0.5</mu_s>
    </sand>
  </materials>
  <walls>
    <cuboid>
      <lo type="numbers">0 0 0</lo>
      <hi type="numbers">0.01 0.01 0.01</hi>
      <material>sand</material>
    </cuboid>
  </walls>
  <dem>
    <dt>1e-06</dt>
  </dem>
  <components type="array">
    <item>
      <id>gen</id>
      <plugin>generator/random_loose</plugin>
      <params>
        <count>10</count>
        <psd>uniform_1mm</psd>
        <material>sand</material>
      </params>
    </item>
    <item>
      <id>hertz</id>
      <plugin>contact/hertz_mindlim</plugin>
    </item>
    <item>
      <id>series</id>
      <plugin>sink/time_series</plugin>
      <params>
        <metrics>kinetic_energy</metrics>
      </params>
      <every>
        <steps>5</steps>
      </every>
    </item>
  </components>
  <stages type="array">
    <item>
      <name>fill</name>
      <components type="array">
        <item>gen</item>
      </components>
      <until>
        <steps>0</steps>
      </until>
    </item>
    <item>
      <name>settle</name>
      <components type="array">
        <item>hertz</item>
        <item>series</item>
      </components>
      <until>
        <steps>10</steps>
      </until>
      <max_steps>100</max_steps>
    </item>
  </stages>
</grainlab>
